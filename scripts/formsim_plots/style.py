"""Look shared by every figure: size, matplotlib style, inks, the vehicle palette, labels.

Every figure is exactly 1500 x 900 px: 10 x 6 in at 150 dpi (saved without "tight" bounding
boxes, which would change the size). Vehicle colours come from models/palette.json (a JSON list
of hex colours, cycled), which the video uses too.
"""

import json
import os

import matplotlib

matplotlib.use("Agg")  # before pyplot is imported anywhere

from .errors import SetupError  # noqa: E402

FIG_WIDTH_IN = 10.0
FIG_HEIGHT_IN = 6.0
FIG_DPI = 150  # 10 x 6 in at 150 dpi = 1500 x 900 px

# scripts/formsim_plots/ -> the source folder, which holds models/.
SCRIPTS_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PALETTE_PATH = os.path.join(SCRIPTS_DIR, os.pardir, "models", "palette.json")

# Legends list single lines only up to this many entries; beyond, colours speak for themselves.
MAX_LEGEND_LINES = 12

# Neutral (non-vehicle) inks: references, thresholds, predictions.
REFERENCE_INK = "0.15"
SHADE_INK = "0.92"

STYLE = {
    "font.size": 10,
    "axes.titlesize": 12,
    "axes.labelsize": 11,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "legend.fontsize": 9,
    "legend.framealpha": 0.9,
    "axes.spines.top": False,
    "axes.spines.right": False,
}


def load_palette(path=PALETTE_PATH):
    """The vehicle colours: a non-empty JSON list of '#rrggbb' strings."""
    shown = os.path.normpath(path)
    try:
        with open(path, encoding="utf-8") as f:
            colours = json.load(f)
    except OSError as e:
        raise SetupError(f"{shown}: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise SetupError(f"{shown}:{e.lineno}: invalid JSON: {e.msg}") from None
    if (not isinstance(colours, list) or not colours
            or not all(isinstance(c, str) and matplotlib.colors.is_color_like(c) for c in colours)):
        raise SetupError(f"{shown}: expected a non-empty JSON list of colours like \"#0072B2\"")
    return colours


def vehicle_label(vid):
    return f"Q{vid}"


def pair_label(pair):
    return f"Q{pair[0]}–Q{pair[1]}"
