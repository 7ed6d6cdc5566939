"""Report figures as SVG text (vector graphics in the PDF)."""

from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

plt.rcParams.update(
    {
        "font.family": "DejaVu Sans",
        "font.size": 8,
        "axes.grid": True,
        "grid.linewidth": 0.4,
        "grid.alpha": 0.5,
        "axes.linewidth": 0.6,
        "lines.linewidth": 1.0,
        "svg.hashsalt": "eurocheck",  # identical input gives identical SVG
        # text as <text> in the report's own font (DejaVu Sans), not as glyph paths: the PDF of
        # the 20 m case renders in 1.7 s instead of 2.1 s (benchmarks/startup_cli.py)
        "svg.fonttype": "none",
        # train and project names are the user's text: "$x^$" must print as typed, not as mathtext
        "text.parse_math": False,
    }
)


def _legend_label(name: str) -> str:
    """`name` as a legend entry; matplotlib leaves out labels that start with "_"."""
    return " " + name if name.startswith("_") else name


def _svg(fig) -> str:
    buffer = io.StringIO()
    fig.savefig(buffer, format="svg", bbox_inches="tight", metadata={"Date": None, "Creator": "eurocheck"})
    plt.close(fig)
    text = buffer.getvalue()
    return text[text.index("<svg") :]


def _plot_speed_curve(ax, speed: np.ndarray, value: np.ndarray, **style) -> None:
    """One curve against speed; a non-finite value (not computed there) leaves a gap, and a value
    between two gaps shows as a dot instead of vanishing."""
    value = np.asarray(value, dtype=float)
    ax.plot(speed, value, marker="." if not np.isfinite(value).all() else None, markersize=3, **style)


def _speed_axis(ax, curves) -> None:
    """The analysed speeds as the x range even where no curve has a value; where none has any, the
    axes say so instead of showing an empty frame around zero."""
    if any(np.isfinite(np.asarray(value, dtype=float)).any() for _, _, value in curves):
        return
    speeds = np.concatenate([np.asarray(speed, dtype=float) for _, speed, _ in curves]) if curves else np.zeros(0)
    if speeds.size:
        low, high = speeds.min(), speeds.max()
        if low == high:
            low, high = low - 5.0, high + 5.0
        ax.set_xlim(low, high)
    ax.text(0.5, 0.5, "not computed at any speed (the notes say why)", transform=ax.transAxes, ha="center", va="center", fontsize=8, color="#555555")


def envelope_figure(
    curves: list[tuple[str, np.ndarray, np.ndarray]],
    ylabel: str,
    limit: float | None = None,
    limit_label: str = "",
    governing: tuple[float, float] | None = None,
) -> str:
    """Maximum response against speed, one curve per train, the limit as a dashed line.

    Args:
        curves: (train name, speeds [km/h], values [plot unit]) per train.
        limit: limit value [plot unit], drawn when given.
        governing: (speed [km/h], value) of the governing case, marked.
    """
    fig, ax = plt.subplots(figsize=(6.6, 3.4))
    colours = plt.get_cmap("tab10")
    for i, (name, speed, value) in enumerate(curves):
        _plot_speed_curve(ax, speed, value, color=colours(i % 10), label=_legend_label(name), linestyle="-" if i < 10 else "--")
    _speed_axis(ax, curves)
    if limit is not None:
        ax.axhline(limit, color="#b00020", linestyle="--", linewidth=1.2, label=limit_label)
    if governing is not None:
        ax.plot(*governing, marker="o", markersize=5, markerfacecolor="none", markeredgecolor="black", linestyle="none", label="governing")
    ax.set_xlabel("Train speed [km/h]")
    ax.set_ylabel(ylabel)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=6.5, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    return _svg(fig)


def history_figure(
    time: np.ndarray,
    value: np.ndarray,
    ylabel: str,
    title: str,
    exit_time: float,
    limit: float | None = None,
    xlabel: str = "Time from the entry of the first axle [s]",
    exit_label: str = " last axle leaves",
) -> str:
    """A time history with the instant the last axle leaves (or `exit_label`) and the +- limit."""
    fig, ax = plt.subplots(figsize=(6.6, 2.6))
    ax.plot(time, value, color="#1f4e79", linewidth=0.6)
    ax.axvline(exit_time, color="grey", linestyle=":", linewidth=0.8)
    ax.annotate(exit_label, (exit_time, 0.97), xycoords=("data", "axes fraction"), fontsize=6.5, ha="left", va="top", color="grey")
    if limit is not None:
        for sign in (1, -1):
            ax.axhline(sign * limit, color="#b00020", linestyle="--", linewidth=1.0)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=8)
    return _svg(fig)


def overlay_figure(curves: list[tuple[str, np.ndarray, np.ndarray]], ylabel: str, limits: list[tuple[str, float]]) -> str:
    """Curves against speed with every distinct limit as a dashed line."""
    fig, ax = plt.subplots(figsize=(6.6, 3.4))
    colours = plt.get_cmap("tab10")
    for i, (name, speed, value) in enumerate(curves):
        _plot_speed_curve(ax, speed, value, color=colours(i % 10), label=_legend_label(name))
    _speed_axis(ax, curves)
    styles = ["--", "-.", ":", (0, (5, 1))]
    seen = {}
    for label, value in limits:
        if value in seen:
            continue
        seen[value] = label
        ax.axhline(value, color="#b00020", linestyle=styles[len(seen) % len(styles) - 1], linewidth=1.1, label=f"limit {label}")
    ax.set_xlabel("Train speed [km/h]")
    ax.set_ylabel(ylabel)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=6.5, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    return _svg(fig)
