"""The pipeline's PNG of a figure: drawn at DPI, a palette image, written atomically."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
from matplotlib.backends.backend_agg import FigureCanvasAgg
from PIL import Image

from drlbench.store.outputs import atomic_path

DPI = 110
#: Colours of a saved figure: matplotlib's flat colours and their anti-aliasing fit a palette, at
#: about a quarter of the bytes of an RGBA PNG (the report embeds every figure: 35 MB of them at
#: thesis size otherwise), and encoding it takes less time than the RGBA PNG.
PALETTE = 256


def save(fig: plt.Figure, path: str | Path) -> None:
    """Write a figure as the pipeline's PNG (DPI, a PALETTE-colour palette: median 2 levels off the
    RGBA rendering, more on anti-aliased edges), atomically (never half a file under its name),
    and free it: one job draws a study's figures."""
    try:
        fig.set_dpi(DPI)  # drawn at it (layout.grid): layout.finish placed everything, "tight" would measure it all again
        canvas = FigureCanvasAgg(fig)
        canvas.draw()
        image = Image.frombuffer("RGBA", canvas.get_width_height(physical=True), canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
        # No dithering: it would speckle flat areas and compress worse.
        palette = image.quantize(PALETTE, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
        with atomic_path(path) as tmp:
            palette.save(tmp, format="PNG")
    finally:
        plt.close(fig)
