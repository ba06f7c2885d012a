"""Line charts as SVG (white background, grey grid, framed plot, legend box), written without libraries."""
import math
from xml.sax.saxutils import escape

COLOURS = ("#000000", "#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f")
WIDTH, HEIGHT = 800, 560
LEFT, RIGHT, TOP, BOTTOM = 80, 20, 50, 60


def nice_step(span, target_lines=8):
    """A grid step of 1, 2 or 5 times a power of ten giving about `target_lines` lines."""
    if span <= 0:
        return 1.0
    raw = span / target_lines
    power = 10 ** math.floor(math.log10(raw))
    return next(m * power for m in (1, 2, 5, 10) if m * power >= raw)


def _range(values):
    low, high = min(values), max(values)
    if high - low < 1e-12:
        low, high = low - 0.5, high + 0.5
    return low, high


def _window(series, equal_aspect):
    xs = [x for _, points in series for x, _ in points]
    ys = [y for _, points in series for _, y in points]
    (x0, x1), (y0, y1) = _range(xs), _range(ys)
    if equal_aspect:  # same metres per pixel on both axes, so a top view is not distorted
        width, height = WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM
        scale = max((x1 - x0) / width, (y1 - y0) / height)
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        x0, x1 = cx - scale * width / 2, cx + scale * width / 2
        y0, y1 = cy - scale * height / 2, cy + scale * height / 2
    return x0, x1, y0, y1


def _label(value, step):
    decimals = 0 if step >= 1 else int(math.ceil(-math.log10(step)))
    return f"{0.0 if abs(value) < step / 2 else value:.{decimals}f}"


def _grid(out, window, to_px):
    x0, x1, y0, y1 = window
    out.append('<g stroke="#dddddd" stroke-width="1" font-size="12" fill="#444444">')
    step = nice_step(x1 - x0)
    x = math.ceil(x0 / step) * step
    while x <= x1 + 1e-9:
        px, _ = to_px(x, y0)
        out.append(f'<line x1="{px:.1f}" y1="{TOP}" x2="{px:.1f}" y2="{HEIGHT - BOTTOM}"/>'
                   f'<text stroke="none" x="{px:.1f}" y="{HEIGHT - BOTTOM + 18}" text-anchor="middle">'
                   f'{_label(x, step)}</text>')
        x += step
    step = nice_step(y1 - y0)
    y = math.ceil(y0 / step) * step
    while y <= y1 + 1e-9:
        _, py = to_px(x0, y)
        out.append(f'<line x1="{LEFT}" y1="{py:.1f}" x2="{WIDTH - RIGHT}" y2="{py:.1f}"/>'
                   f'<text stroke="none" x="{LEFT - 6}" y="{py + 4:.1f}" text-anchor="end">{_label(y, step)}</text>')
        y += step
    out.append("</g>")


def _legend(out, series):
    x, y = LEFT + 12, TOP + 18
    height = 20 * len(series) + 8
    width = 14 + 8 * max(len(name) for name, _ in series) + 40
    out.append(f'<rect x="{x - 6}" y="{y - 16}" width="{width}" height="{height}" fill="white" '
               f'fill-opacity="0.85" stroke="#999999"/>')
    for index, (name, _) in enumerate(series):
        colour = COLOURS[index % len(COLOURS)]
        out.append(f'<line x1="{x}" y1="{y - 4}" x2="{x + 28}" y2="{y - 4}" stroke="{colour}" stroke-width="2"/>'
                   f'<text x="{x + 36}" y="{y}" font-size="13">{escape(name)}</text>')
        y += 20


def line_chart(path, title, x_label, y_label, series, equal_aspect=False, markers=False):
    """series: [(name, [(x, y), ...])], drawn in COLOURS order (the first is black: the reference)."""
    series = [(name, points) for name, points in series if points]
    if not series:
        raise ValueError(f"{path}: nothing to plot")
    window = _window(series, equal_aspect)
    x0, x1, y0, y1 = window

    def to_px(x, y):
        return (LEFT + (x - x0) / (x1 - x0) * (WIDTH - LEFT - RIGHT),
                HEIGHT - BOTTOM - (y - y0) / (y1 - y0) * (HEIGHT - TOP - BOTTOM))

    out = ['<?xml version="1.0" encoding="UTF-8"?>',
           f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" font-family="sans-serif">',
           '<rect width="100%" height="100%" fill="white"/>',
           f'<text x="{LEFT}" y="{TOP - 20}" font-size="16">{escape(title)}</text>']
    _grid(out, window, to_px)
    out.append(f'<rect x="{LEFT}" y="{TOP}" width="{WIDTH - LEFT - RIGHT}" height="{HEIGHT - TOP - BOTTOM}" '
               f'fill="none" stroke="#333333"/>')
    out.append(f'<text x="{(LEFT + WIDTH - RIGHT) / 2}" y="{HEIGHT - 18}" text-anchor="middle" font-size="14">'
               f'{escape(x_label)}</text>')
    out.append(f'<text x="18" y="{(TOP + HEIGHT - BOTTOM) / 2}" text-anchor="middle" font-size="14" '
               f'transform="rotate(-90 18 {(TOP + HEIGHT - BOTTOM) / 2})">{escape(y_label)}</text>')
    for index, (name, points) in enumerate(series):
        colour = COLOURS[index % len(COLOURS)]
        coordinates = " ".join("{:.1f},{:.1f}".format(*to_px(x, y)) for x, y in points)
        out.append(f'<polyline fill="none" stroke="{colour}" stroke-width="2" points="{coordinates}"/>')
        if markers:
            out.extend('<circle cx="{:.1f}" cy="{:.1f}" r="3" fill="{}"/>'.format(*to_px(x, y), colour)
                       for x, y in points)
    _legend(out, series)
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
