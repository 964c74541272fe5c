"""The shipped typeface (sandbox/fonts): DejaVu Sans loads for pygame and is kerned."""

from __future__ import annotations

import pytest

from cablebot.sandbox.render.fonts import BOLD, FONT_DIR, REGULAR, pygame_font

pygame = pytest.importorskip("pygame")


def test_the_ttfs_and_their_licence_are_package_data():
    assert REGULAR.stat().st_size > 100_000 and BOLD.stat().st_size > 100_000
    assert "Bitstream Vera" in (FONT_DIR / "LICENSE").read_text()


@pytest.mark.parametrize("px", [12, 18, 24, 36])
def test_kerning_pulls_pairs_together(px):
    """DejaVu's kerning is applied: a run of kerned pairs is narrower than the letters' own
    advances (pygame.font's SDL_ttf would give exactly the sum: no kerning)."""
    font = pygame_font(px)
    for pair in ("AV", "To", "Ty"):
        apart = 8 * (font.size(pair[0])[0] + font.size(pair[1])[0])
        assert font.size(pair * 8)[0] < apart - 8, (pair, px)


def test_render_matches_size():
    font = pygame_font(18)
    for text in ("recomputed in 38 ms", "b^-1 a b", "g", "T"):
        assert font.render(text, True, (0, 0, 0)).get_width() == font.size(text)[0]
        assert font.render(text, True, (0, 0, 0)).get_height() == font.get_height()


def test_sizes_are_em_pixels_and_cached():
    assert pygame_font(18) is pygame_font(18)
    h18, h24 = pygame_font(18).get_height(), pygame_font(24).get_height()
    assert 18 <= h18 < 24 <= h24  # line height at least the em size
    assert pygame_font(18, bold=True).size("workspace")[0] > pygame_font(18).size("workspace")[0]
