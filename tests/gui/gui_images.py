"""Pixel checks of the GUI screenshots (PNG read with matplotlib, counted with numpy)."""

import numpy as np
from matplotlib.image import imread


def read_rgb8(path):
    """(h, w, 3) uint8 pixels of a PNG."""
    image = imread(path)
    if image.dtype != np.uint8:
        image = np.round(image * 255.0).astype(np.uint8)
    return image[..., :3]


def colour_counts(pixels, colours, tolerance=2):
    """How many pixels match each colour (0..1 floats) to within ``tolerance`` of 255."""
    flat = pixels.reshape(-1, 3).astype(np.int64)
    targets = np.round(np.asarray(colours, dtype=np.float64)[:, :3] * 255.0).astype(np.int64)
    return np.array([int(np.all(np.abs(flat - t) <= tolerance, axis=1).sum()) for t in targets])


def background_fraction(pixels, background=(255, 255, 255)):
    return float(np.all(pixels.reshape(-1, 3) == np.asarray(background), axis=1).mean())
