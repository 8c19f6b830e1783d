"""Text summaries of runs for the terminal."""

from __future__ import annotations

from robocosim.runfolder import stopped_at


def _mm(value) -> str:
    return "-" if value is None else f"{1e3 * value:.3f}"


def _num(value, fmt="{:.1f}") -> str:
    return "-" if value is None else fmt.format(value)


def one_line(result) -> str:
    m = result.metrics
    w0, w1 = m["error_window_s"]
    text = (f"{m['scenario']}: {m['status']}; |x - x_d| over [{w0:g}, {w1:g}] s: max "
            f"{_mm(m['max_err_m'])} mm, RMS {_mm(m['rms_err_m'])} mm")
    if m.get("peak_abs_tau_Nm") is not None:
        text += f"; peak |tau| {m['peak_abs_tau_Nm']:.1f} N.m"
    if m.get("realtime_factor") is not None:
        text += (f"; paced x{m['realtime_factor']:g}: lateness p99 "
                 f"{_num(m['lateness_p99_s'] and 1e3 * m['lateness_p99_s'], '{:.3f}')} ms, "
                 f"max {_num(m['lateness_max_s'] and 1e3 * m['lateness_max_s'], '{:.3f}')} ms, "
                 f"{m['overruns']} overruns")
    if m["status"] != "ok":
        when = stopped_at(m)
        text += f" ({m['message']}" + (f" at t = {when:.3f} s)" if when is not None else ")")
    return text


HEADER = ("scenario", "status", "max err [mm]", "RMS err [mm]", "peak |tau| [N.m]",
          "min |det J_hat|")


def table_rows(results) -> list[tuple[str, ...]]:
    rows = []
    for r in results:
        m = r.metrics
        status = m["status"]
        if status != "ok" and stopped_at(m) is not None:
            status += f" at {stopped_at(m):.3f} s"
        rows.append((m["scenario"], status, _mm(m["max_err_m"]), _mm(m["rms_err_m"]),
                     _num(m.get("peak_abs_tau_Nm")),
                     _num(m["min_abs_det_Jhat"], "{:.3f}")))
    return rows


def table(results, window=None) -> str:
    """An aligned plain-text table of runs (the `robocosim paper` summary)."""
    rows = [HEADER] + table_rows(results)
    widths = [max(len(row[i]) for row in rows) for i in range(len(HEADER))]
    lines = ["  ".join(cell.ljust(w) if i < 2 else cell.rjust(w)
                       for i, (cell, w) in enumerate(zip(row, widths))) for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    if window:
        lines.append(f"errors over t in [{window[0]:g}, {window[1]:g}] s; peak |tau| over the "
                     f"whole run (torque laws)")
    return "\n".join(lines)
