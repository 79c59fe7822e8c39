// Progress lines of long phases: the share done, the rate and the estimated time left.
#pragma once
#include <fmt/format.h>

#include <cmath>
#include <string>

namespace pdshell {

// "1m 05s", "3.2 s", "2h 10m": a duration for a progress line.
inline std::string format_duration(double s) {
  if (!(s >= 0.0) || !std::isfinite(s)) return "?";
  if (s < 60.0) return fmt::format("{:.1f} s", s);
  const long t = std::lround(s);
  if (t < 3600) return fmt::format("{}m {:02d}s", t / 60, t % 60);
  return fmt::format("{}h {:02d}m", t / 3600, (t % 3600) / 60);
}

// "42.0 %, 120 steps/s, ETA 1m 05s" for `done` of `total` units after `elapsed` seconds,
// `done_here` of them in this run (a restart's earlier ones take no time here).
inline std::string progress_text(double done, double total, double done_here, double elapsed,
                                 const char* unit) {
  const double rate = elapsed > 0.0 ? done_here / elapsed : 0.0;
  const double left = rate > 0.0 ? (total - done) / rate : NAN;
  return fmt::format("{:.1f} %, {:.3g} {}/s, ETA {}", total > 0 ? 100.0 * done / total : 100.0,
                     rate, unit, format_duration(left));
}

}  // namespace pdshell
