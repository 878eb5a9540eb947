"""wind.png (runs with a `wind:` block only): the air's velocity at each vehicle against time,
North above East, drawn from timeseries.csv's wind_north_i and wind_east_i columns in the
vehicles' colours, with the steady wind mean + A sin(2 pi t / P) of summary.json's wind block as
the reference; the gusts' sigma (as flown and as measured along and across the mean) is in the
legend."""

import math

import numpy as np
from matplotlib.lines import Line2D

from .figure import Figure, legend_outside, new_figure, shade_takeoff, time_axis
from .style import MAX_LEGEND_LINES, REFERENCE_INK, vehicle_label


def steady_wind(wind, t):
    """mean + A sin(2 pi t / P) per axis (North, East): the wind without the gusts."""
    phase = np.sin(2.0 * math.pi * t / wind["sinusoid_period_s"])
    return tuple(wind["mean_ne_mps"][a] + wind["sinusoid_amplitude_ne_mps"][a] * phase
                 for a in (0, 1))


def gust_label(wind):
    """The legend's line about the gusts, or None without them."""
    if wind["gust_sigma_mps"] is None:
        return None
    text = f"gusts ({wind['model']}, {wind['correlation']}): σ = {wind['gust_sigma_mps']:.3g} m/s"
    lon, lat = (wind["gust_sigma_measured_longitudinal_mps"],
                wind["gust_sigma_measured_lateral_mps"])
    if lon is not None and lat is not None:
        text += f"\nmeasured σ along the mean {lon:.3g}, across {lat:.3g} m/s"
    return text


def plot_wind(run, colours):
    wind = run.summary["wind"]
    fig, axes = new_figure(2)
    steady = steady_wind(wind, run.t)
    has_sinusoid = any(a != 0.0 for a in wind["sinusoid_amplitude_ne_mps"])
    steady_name = "mean + sinusoid" if has_sinusoid else "mean"
    for ax, (axis_name, series, ref) in zip(axes, (("North", run.wind_n, steady[0]),
                                                   ("East", run.wind_e, steady[1]))):
        shade = shade_takeoff(ax, run.summary)
        for k, vid in enumerate(run.ids):
            ax.plot(run.t, series[vid], color=colours[k % len(colours)], lw=1.2,
                    label=vehicle_label(vid))
        ax.plot(run.t, ref, color=REFERENCE_INK, lw=1.4, ls="--",
                label=f"steady wind ({steady_name})")
        ax.set_ylabel(f"$w_{axis_name[0]}$ [m/s]")
        ax.set_title(axis_name, loc="left", fontsize=10)
        handles, _ = ax.get_legend_handles_labels()
        if len(handles) > MAX_LEGEND_LINES:
            handles = handles[-1:]
        gusts = gust_label(wind)
        if gusts is not None:
            handles.append(Line2D([], [], color="none", label=gusts))
        legend_outside(ax, handles + ([shade] if shade is not None else []))
    time_axis(axes[-1], run.t)
    fig.suptitle(f"Air velocity at each vehicle — {run.title_tag}")
    return fig


FIGURES = (Figure("wind.png", plot_wind, 1),)
