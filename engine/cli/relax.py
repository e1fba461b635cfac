"""``python -m engine relax``: relax a droplet to equilibrium (placeholder)."""


def add_parser(sub):
    p = sub.add_parser("relax", help="relax a droplet to its equilibrium shape")
    p.set_defaults(func=run)


def run(args) -> int:
    raise NotImplementedError
