"""The typeface every front end draws text with: DejaVu Sans Condensed, shipped as package data.

pygame's built-in font spaces letters unevenly at small sizes ("recompu ted", "ca nnot"); DejaVu
Sans has hinting and a kerning table.  ``pygame.font`` (SDL_ttf as pygame-ce bundles it) does not
apply DejaVu's kerning, ``pygame.freetype`` does, so :func:`pygame_font` returns a
:class:`KernedFont`: FreeType with kerning on, behind the two calls the canvas makes of a
``pygame.font.Font`` (``size``, ``render``); ``AVAV...`` is then narrower than its letters' advances
(tests/test_fonts.py).  The TTFs and their licence (Bitstream Vera licence,
DejaVu changes in the public domain: free to redistribute) sit beside this module, so the wheel
carries them.  The condensed cut of DejaVu Sans keeps the dense scenes' labels (``cluttered-20``'s
cable words) clear of each other at the same size (tests/test_labels.py); its letters are as
legible, 10 % narrower.  :func:`pygame_font` loads one size once; :data:`CSS_FONT_STACK` is what the
widget's HTML canvas asks the page for (the page's own font stack, JupyterLab's UI fonts).

Sizes: :func:`pygame_font` takes pixels of the em square.  The renderer's text sizes
(``Canvas.text(size=...)``) are the numbers it always used with pygame's default font, which
pygame draws at ``0.6875 * size`` pixels; :func:`em_px` keeps that, so every layout measured in
those sizes keeps its proportions with the new face.

>>> em_px(16), em_px(25)
(11, 17)

>>> REGULAR.name, REGULAR.is_file(), BOLD.is_file()
('DejaVuSansCondensed.ttf', True, True)
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Any

__all__ = ["FONT_DIR", "REGULAR", "BOLD", "CSS_FONT_STACK", "EM_RATIO", "KernedFont", "em_px", "font_path",
           "pygame_font"]

FONT_DIR = Path(__file__).resolve().parent
REGULAR = FONT_DIR / "DejaVuSansCondensed.ttf"
BOLD = FONT_DIR / "DejaVuSansCondensed-Bold.ttf"
CSS_FONT_STACK = ('system-ui, -apple-system, blinkmacsystemfont, "Segoe UI", helvetica, arial, '
                  '"DejaVu Sans", sans-serif')
"""JupyterLab's ``--jp-ui-font-family``: the widget's canvas text matches the page around it."""


EM_RATIO = 0.6875
"""pygame's default font is drawn at this fraction of the size asked for."""


def em_px(size: float) -> int:
    """The em in pixels for a renderer text size (see the module docstring)."""
    return max(1, round(size * EM_RATIO))


def font_path(bold: bool = False) -> Path:
    """The TTF file for regular or bold text."""
    return BOLD if bold else REGULAR


class KernedFont:
    """DejaVu Sans Condensed through ``pygame.freetype`` with kerning, with ``pygame.font.Font``'s
    ``size`` / ``render`` / ``get_height`` (boxes padded to the advances, one line height)."""

    def __init__(self, px: int, bold: bool = False) -> None:
        import pygame.freetype

        if not pygame.freetype.get_init():
            pygame.freetype.init()
        self.px = max(1, int(px))
        self._f = pygame.freetype.Font(str(font_path(bold)), self.px)
        self._f.kerning = True
        self._f.pad = True
        self._height = int(self._f.get_rect("Ag").height)

    def size(self, text: str) -> tuple[int, int]:
        """Width (kerned advances) and line height of ``text`` in pixels."""
        r = self._f.get_rect(text)
        return int(r.width), self.get_height()

    def get_height(self) -> int:
        """The line height: every rendered (non-empty) line is this tall."""
        return self._height

    def render(self, text: str, antialias: bool, color: Any) -> Any:
        """A surface with ``text`` on a transparent background (``antialias`` as pygame.font)."""
        self._f.antialiased = bool(antialias)
        surf, _rect = self._f.render(text, fgcolor=tuple(color))
        return surf


@lru_cache(maxsize=128)
def pygame_font(px: int, bold: bool = False) -> KernedFont:
    """DejaVu Sans Condensed at ``px`` pixels of the em square, kerned (cached per size)."""
    return KernedFont(px, bold)
