"""``python -m engine loft-table``: lofting accuracy of the report's hemisphere (placeholder)."""


def add_parser(sub):
    p = sub.add_parser("loft-table", help="loft the report's hemisphere at several grids and degrees")
    p.set_defaults(func=run)


def run(args) -> int:
    raise NotImplementedError
