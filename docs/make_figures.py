"""Draw the README's figures from divecore's own computation: python docs/make_figures.py

Writes docs/figures/*.png (needs the plot extra: pip install '.[plot]').
"""

from __future__ import annotations

import pathlib

from divecore import figures

HERE = pathlib.Path(__file__).resolve().parent / "figures"
SHOWN = ["Lsphereall", "E5slow", "E7slow", "E5tk", "Lqfullcurve", "areas", "model", "9stage"]


def main() -> None:
    HERE.mkdir(exist_ok=True)
    for name in SHOWN:
        path = HERE / f"{name}.png"
        figures.render(name, path, dpi=72)
        print(f"wrote {path.relative_to(HERE.parent.parent)}")


if __name__ == "__main__":
    main()
