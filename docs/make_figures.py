"""Draw the README's figures and a frame of the animation from divecore's own computation:
python docs/make_figures.py

Writes docs/figures/*.png (needs the plot extra: pip install '.[plot]').
"""

from __future__ import annotations

import pathlib

from divecore import plots

HERE = pathlib.Path(__file__).resolve().parent / "figures"
SHOWN = ["Lsphereall", "E5slow", "E7slow", "E5tk", "Lqfullcurve", "areas", "model", "9stage"]


def main() -> None:
    HERE.mkdir(exist_ok=True)
    for name in SHOWN:
        path = HERE / f"{name}.png"
        plots.render(name, path, dpi=72)
        print(f"wrote {path.relative_to(HERE.parent.parent)}")
    # A frame of the 513XD's animation, in the middle of stage 5 (the fast twist).
    import divecore
    from divecore.plots import animation

    dive = divecore.dive_from_code("513XD")
    middle = sum(s.duration for s in dive.stages[:4]) + dive.stages[4].duration / 2
    for frame in animation.frames(dive, fps=25, size=(360, 360)):
        if frame.time >= middle:
            path = HERE / "animation_frame.png"
            frame.image.save(path)
            print(f"wrote {path.relative_to(HERE.parent.parent)}")
            break


if __name__ == "__main__":
    main()
