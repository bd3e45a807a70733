#pragma once

// The stability verdict of a column run, collapse or stable, and the early
// stop once it is certain.
//
// The regularised law (Eq. 10) never lets a loaded column be perfectly at
// rest: below the yield criterion it is a fluid of viscosity eta_max and
// creeps at a shear rate ~ stress / eta_max (a resolved run of the
// reference Basilisk code of a stable column crept by ~0.005 H0 by t = 5). The
// criterion therefore compares the motion with thresholds well above
// that creep and well below a collapse:
//
//   displacement  D(t) = max_{s <= t} max(|x_f(s) - R0|, |H0 - h(s)|,
//                 max_k |X_k(s) - X_k(0)|) / H0, x_f the runout, h the
//                 height on the axis, X_k the material tracers,
//   collapse      as soon as D > D_c (default 0.05 H0: 10x the creep of a
//                 stable column by t = 5; a collapse moves the front by
//                 O(R0)); this is final (the material does not come back);
//   stable        when all of: t >= t_min (the initial, hydrostatic state
//                 must have loaded the corner), the granular max |u| <
//                 v_c sqrt(g R0) (the paper's 1e-2) and not larger than it
//                 was a window earlier (decaying or steady creep), and the
//                 displacement extrapolated to the end time at the current
//                 speed, D + max|u| (t_end - t) / H0, still below D_c: the
//                 column cannot reach the collapse threshold before the end
//                 even if it kept creeping at its current, decaying rate.
//   stopped       (after a collapse) max |u| < v_c sqrt(g R0) over a whole
//                 window: the deposit has stopped.
//
// Times are in the units of the run; the thresholds given in sqrt(g R0)
// and sqrt(R0/g) are scaled by the caller.

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace slump::fem
{
  class StabilityMonitor
  {
  public:
    enum class Verdict
    {
      undecided,
      collapse,
      stable
    };

    StabilityMonitor(double R0,
                     double H0,
                     double displacement_threshold, // in H0
                     double velocity_threshold,     // absolute
                     double minimum_time,           // absolute
                     double window,                 // absolute
                     double end_time)
        : R0(R0)
        , H0(H0)
        , D_c(displacement_threshold)
        , v_c(velocity_threshold)
        , t_min(minimum_time)
        , window(window)
        , t_end(end_time)
    {
    }

    /// Record the state at time t; returns the verdict so far.
    Verdict update(double t,
                   double runout,
                   double height,
                   double max_speed,
                   double material_displacement)
    {
      const double d = std::max({std::abs(runout - R0),
                                 std::abs(H0 - height),
                                 material_displacement})
                       / H0;
      displacement = std::max(displacement, d);
      history.emplace_back(t, max_speed);
      if (displacement > D_c)
        verdict = Verdict::collapse;
      else if (verdict != Verdict::collapse && t >= t_min && max_speed < v_c
               && max_speed <= speed_at(t - window)
               && displacement + max_speed * (t_end - t) / H0 < D_c)
        verdict = Verdict::stable;
      return verdict;
    }

    /// Collapse and the granular max |u| below v_c over the last window.
    bool stopped(double t) const
    {
      if (verdict != Verdict::collapse || history.empty()
          || history.front().first > t - window)
        return false;
      for (auto it = history.rbegin(); it != history.rend(); ++it)
      {
        if (it->first < t - window)
          break;
        if (it->second >= v_c)
          return false;
      }
      return true;
    }

    Verdict get_verdict() const
    {
      return verdict;
    }
    double max_displacement() const
    {
      return displacement * H0;
    }
    static std::string name(Verdict v)
    {
      return v == Verdict::collapse ? "collapse"
             : v == Verdict::stable ? "stable"
                                    : "undecided";
    }

    /// State for checkpoints.
    std::vector<double> state() const
    {
      std::vector<double> s = {double(int(verdict)), displacement};
      for (const auto &h : history)
        s.push_back(h.first), s.push_back(h.second);
      return s;
    }
    void set_state(const std::vector<double> &s)
    {
      verdict      = Verdict(int(s.at(0)));
      displacement = s.at(1);
      history.clear();
      for (std::size_t k = 2; k + 1 < s.size(); k += 2)
        history.emplace_back(s[k], s[k + 1]);
    }

  private:
    /// max |u| recorded at the last time <= t (+infinity before the first).
    double speed_at(double t) const
    {
      double v = 1e300;
      for (const auto &h : history)
        if (h.first <= t)
          v = h.second;
      return v;
    }

    double  R0, H0, D_c, v_c, t_min, window, t_end;
    Verdict verdict      = Verdict::undecided;
    double  displacement = 0.;
    std::vector<std::pair<double, double>> history;
  };
} // namespace slump::fem
