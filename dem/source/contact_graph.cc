#include <slump/dem/bond_model.h>
#include <slump/dem/contact_graph.h>

#include <metis.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace slump::dem
{
  // Candidate pairs from a uniform cell grid: cell size 1.01 (2 R_max +
  // rough distance), so that any pair within the rough distance lies in the
  // same or in neighbouring cells; each cell is tested against itself and
  // four of its neighbours (E, NW, N, NE) so that every pair is seen once.
  void ContactGraph::find_pairs(const Disks             &disks,
                                const std::vector<Wall> &walls,
                                const double             rough,
                                const double             alert)
  {
    new_a.clear();
    new_b.clear();
    new_wall.clear();
    new_close.clear();
    const std::size_t n = disks.size();
    if (n == 0)
      return;
    double xmin = disks.x[0], xmax = xmin, ymin = disks.y[0], ymax = ymin;
    for (std::size_t k = 1; k < n; ++k)
    {
      xmin = std::min(xmin, disks.x[k]);
      xmax = std::max(xmax, disks.x[k]);
      ymin = std::min(ymin, disks.y[k]);
      ymax = std::max(ymax, disks.y[k]);
    }
    if (!std::isfinite(xmin + xmax + ymin + ymax))
      throw std::runtime_error("contact detection: a disk position is not "
                               "finite (the run diverged)");
    double cell = 1.01 * (2. * disks.max_radius() + rough);
    // A few disks far away must not make the grid huge.
    while ((std::floor((xmax - xmin) / cell) + 1.)
             * (std::floor((ymax - ymin) / cell) + 1.)
           > 4. * n + 64.)
      cell *= 1.5;
    const std::size_t ncx = std::size_t((xmax - xmin) / cell) + 1;
    const std::size_t ncy = std::size_t((ymax - ymin) / cell) + 1;
    // Counting sort of the disks by cell.
    cell_start.assign(ncx * ncy + 1, 0);
    std::vector<std::uint32_t> &of = new_b; // scratch: cell of each disk
    of.resize(n);
    for (std::size_t k = 0; k < n; ++k)
    {
      const std::size_t cx = std::size_t((disks.x[k] - xmin) / cell);
      const std::size_t cy = std::size_t((disks.y[k] - ymin) / cell);
      of[k]                = std::uint32_t(cy * ncx + cx);
      ++cell_start[of[k] + 1];
    }
    for (std::size_t c = 0; c < ncx * ncy; ++c)
      cell_start[c + 1] += cell_start[c];
    cell_disks.resize(n);
    {
      std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
      for (std::size_t k = 0; k < n; ++k)
        cell_disks[fill[of[k]]++] = std::uint32_t(k);
    }
    new_b.clear();

    auto test = [&](const std::uint32_t p, const std::uint32_t q)
    {
      const double dx = disks.x[q] - disks.x[p], dy = disks.y[q] - disks.y[p];
      const double d2    = dx * dx + dy * dy;
      const double reach = disks.radius[p] + disks.radius[q] + rough;
      if (d2 <= reach * reach)
      {
        const double close = disks.radius[p] + disks.radius[q] + alert;
        new_a.push_back(std::min(p, q));
        new_b.push_back(std::max(p, q));
        new_wall.push_back(0);
        new_close.push_back(d2 <= close * close);
      }
    };
    for (std::size_t cy = 0; cy < ncy; ++cy)
      for (std::size_t cx = 0; cx < ncx; ++cx)
      {
        const std::size_t c = cy * ncx + cx;
        for (std::uint32_t s = cell_start[c]; s < cell_start[c + 1]; ++s)
        {
          const std::uint32_t p = cell_disks[s];
          for (std::uint32_t t = s + 1; t < cell_start[c + 1]; ++t)
            test(p, cell_disks[t]);
          // Neighbours E, and the row above: NW, N, NE.
          const long nb[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
          for (const auto &o : nb)
          {
            const long qx = long(cx) + o[0], qy = long(cy) + o[1];
            if (qx < 0 || qx >= long(ncx) || qy >= long(ncy))
              continue;
            const std::size_t d = std::size_t(qy) * ncx + std::size_t(qx);
            for (std::uint32_t t = cell_start[d]; t < cell_start[d + 1]; ++t)
              test(p, cell_disks[t]);
          }
        }
      }
    // Disk-wall pairs: few walls, test every disk.
    for (std::size_t w = 0; w < walls.size(); ++w)
      if (walls[w].active)
        for (std::size_t k = 0; k < n; ++k)
        {
          const double gap
            = wall_gap(walls[w], disks.x[k], disks.y[k], disks.radius[k]).gap;
          if (gap <= rough)
          {
            new_a.push_back(std::uint32_t(k));
            new_b.push_back(std::uint32_t(w));
            new_wall.push_back(1);
            new_close.push_back(gap <= alert);
          }
        }
  }

  void ContactGraph::fine_test(const Disks             &d,
                               const std::vector<Wall> &walls,
                               const double             s)
  {
    const std::size_t n = d.size(), np = size();
    // The middle configuration of the disks, once per disk.
    xm.resize(n);
    ym.resize(n);
    for (std::size_t k = 0; k < n; ++k)
    {
      xm[k] = d.x[k] + s * d.vx[k];
      ym[k] = d.y[k] + s * d.vy[k];
    }
    for (auto *v : {&gap, &nx, &ny, &un0})
      v->resize(np);
    const std::uint32_t *__restrict pa = a.data();
    const std::uint32_t *__restrict pb = b.data();
    const double *__restrict x         = xm.data();
    const double *__restrict y         = ym.data();
    const double *__restrict vx        = d.vx.data();
    const double *__restrict vy        = d.vy.data();
    const double *__restrict r         = d.radius.data();
    double *__restrict g               = gap.data();
    double *__restrict ex              = nx.data();
    double *__restrict ey              = ny.data();
    double *__restrict u               = un0.data();
    for (std::size_t p = 0; p < np; ++p)
    {
      // Disk pairs (for a wall pair b is a wall index, clamped to a disk
      // here and overwritten below).
      const std::uint32_t i = pa[p], j = wall[p] ? i : pb[p];
      const double        dx = x[j] - x[i], dy = y[j] - y[i];
      const double        dist = std::sqrt(dx * dx + dy * dy);
      const double        inv  = 1. / dist;
      g[p]                     = dist - r[i] - r[j];
      ex[p]                    = dist > 0. ? dx * inv : 1.;
      ey[p]                    = dist > 0. ? dy * inv : 0.;
      u[p] = (vx[j] - vx[i]) * ex[p] + (vy[j] - vy[i]) * ey[p];
    }
    for (std::size_t p = 0; p < np; ++p)
      if (wall[p])
      {
        const Wall &w = walls[b[p]];
        const auto  k = a[p];
        if (!w.active)
        {
          g[p] = std::numeric_limits<double>::infinity();
          continue;
        }
        // The wall at the middle of the step, seen from the disk.
        const WallGap wg = wall_gap(w, x[k] - s * w.vx, y[k] - s * w.vy, r[k]);
        g[p]             = wg.gap;
        ex[p]            = wg.nx;
        ey[p]            = wg.ny;
        u[p]             = (vx[k] - w.vx) * wg.nx + (vy[k] - w.vy) * wg.ny;
      }
  }

  void ContactGraph::renew_identity()
  {
    static std::atomic<std::uint64_t> lists{0};
    identity = ++lists;
  }

  void ContactGraph::split(const Disks               &disks,
                           const Partition            partition,
                           std::vector<std::uint8_t> &side)
  {
    const std::size_t n = disks.size(), np = new_a.size();
    side.assign(n, 0);
    if (n < 2)
      return;
    if (partition == Partition::metis)
    {
      // The graph of the close disk pairs; a disk weighs its close pairs
      // (walls included), so balanced weights are balanced strips.
      std::vector<idx_t> xadj(n + 1, 0), adjncy, vwgt(n, 1), part(n, 0);
      for (std::size_t p = 0; p < np; ++p)
        if (new_close[p])
        {
          ++vwgt[new_a[p]];
          if (!new_wall[p])
          {
            ++vwgt[new_b[p]];
            ++xadj[new_a[p] + 1];
            ++xadj[new_b[p] + 1];
          }
        }
      for (std::size_t k = 0; k < n; ++k)
        xadj[k + 1] += xadj[k];
      adjncy.resize(xadj[n]);
      std::vector<idx_t> fill(xadj.begin(), xadj.end() - 1);
      for (std::size_t p = 0; p < np; ++p)
        if (new_close[p] && !new_wall[p])
        {
          adjncy[fill[new_a[p]]++] = idx_t(new_b[p]);
          adjncy[fill[new_b[p]]++] = idx_t(new_a[p]);
        }
      idx_t nv = idx_t(n), ncon = 1, nparts = idx_t(tasks.strips), cut = 0;
      idx_t options[METIS_NOPTIONS];
      METIS_SetDefaultOptions(options);
      options[METIS_OPTION_SEED] = 1; // deterministic
      if (METIS_PartGraphRecursive(&nv,
                                   &ncon,
                                   xadj.data(),
                                   adjncy.data(),
                                   vwgt.data(),
                                   nullptr,
                                   nullptr,
                                   &nparts,
                                   nullptr,
                                   nullptr,
                                   options,
                                   &cut,
                                   part.data())
          != METIS_OK)
        throw std::runtime_error("contact graph: METIS could not partition "
                                 "the disks");
      for (std::size_t k = 0; k < n; ++k)
        side[k] = std::uint8_t(part[k]);
      return;
    }
    // The spatial split: across the longer side of the packing, at the
    // quantiles of the close pairs' midpoints (of the disks' centres if
    // there is no close pair), so that each strip holds as many.
    const auto [x0, x1] = std::minmax_element(disks.x.begin(), disks.x.end());
    const auto [y0, y1] = std::minmax_element(disks.y.begin(), disks.y.end());
    const std::vector<double> &c = *x1 - *x0 >= *y1 - *y0 ? disks.x : disks.y;
    std::vector<double>        mid;
    mid.reserve(np);
    for (std::size_t p = 0; p < np; ++p)
      if (new_close[p])
        mid.push_back(new_wall[p] ? c[new_a[p]]
                                  : 0.5 * (c[new_a[p]] + c[new_b[p]]));
    if (mid.empty())
      mid = c;
    std::sort(mid.begin(), mid.end());
    const unsigned      k = tasks.strips;
    std::vector<double> cut(k - 1);
    for (unsigned s = 1; s < k; ++s)
      cut[s - 1] = mid[std::size_t(s) * mid.size() / k];
    for (std::size_t d = 0; d < n; ++d)
      side[d] = std::uint8_t(std::upper_bound(cut.begin(), cut.end(), c[d])
                             - cut.begin());
  }

  // Greedy colouring, one phase of the sweep at a time (the tasks of a
  // phase share no disk, those of two phases are swept one after the
  // other): the first colour free at both disks. Walls do not constrain it
  // (each wall contact gets its own velocity slot). More than 64 colours
  // cannot occur for disks of bounded size ratio; were it to, the last
  // colour would simply hold dependent updates, which a sequential sweep
  // handles correctly.
  void ContactGraph::colour(const std::vector<std::uint8_t> &side,
                            std::vector<std::uint8_t>       &block,
                            std::vector<std::uint8_t>       &colour) const
  {
    const std::size_t n = side.size(), np = new_a.size();
    block.resize(np);
    colour.resize(np);
    for (std::size_t p = 0; p < np; ++p)
      block[p]
        = std::uint8_t(new_wall[p] ? tasks.interior(side[new_a[p]])
                                   : tasks.of(side[new_a[p]], side[new_b[p]]));
    std::vector<std::uint64_t> used(n, 0);
    for (unsigned phase = 0; phase < SweepTasks::n_phases; ++phase)
    {
      std::fill(used.begin(), used.end(), 0);
      const unsigned first = tasks.phase_begin(phase);
      const unsigned end   = tasks.phase_begin(phase + 1);
      for (std::size_t p = 0; p < np; ++p)
      {
        if (block[p] < first || block[p] >= end)
          continue;
        std::uint64_t mask = used[new_a[p]];
        if (!new_wall[p])
          mask |= used[new_b[p]];
        const int c = ~mask ? __builtin_ctzll(~mask) : 63;
        colour[p]   = std::uint8_t(c);
        used[new_a[p]] |= std::uint64_t(1) << c;
        if (!new_wall[p])
          used[new_b[p]] |= std::uint64_t(1) << c;
      }
    }
  }

  void ContactGraph::rebuild(const Disks             &disks,
                             const std::vector<Wall> &walls,
                             const double             rough,
                             const AdhesionRule      &adhesion_rule,
                             const bool               new_pair_cohesive,
                             const double             alert,
                             const Partition          partition,
                             const unsigned           strips)
  {
    if (strips < 2 || strips > 64)
      throw std::invalid_argument("contact graph: the strips must number "
                                  "2 to 64");
    renew_identity();
    tasks.strips = strips;
    find_pairs(disks, walls, rough, alert);
    const std::size_t n = disks.size(), np = new_a.size();

    // Warm start across the rebuild: the old pairs by disk a (CSR, with
    // their other body b and wall flag side by side as one key), then a
    // short scan for each new pair.
    std::vector<std::uint32_t> start(n + 1, 0), old_of(size()), old_key(size());
    for (std::size_t p = 0; p < size(); ++p)
      if (a[p] < n)
        ++start[a[p] + 1];
    for (std::size_t k = 0; k < n; ++k)
      start[k + 1] += start[k];
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t p = 0; p < size(); ++p)
        if (a[p] < n)
        {
          old_key[fill[a[p]]]  = 2 * b[p] + wall[p];
          old_of[fill[a[p]]++] = std::uint32_t(p);
        }
    }
    std::vector<double>       rn(np, 0.), rt(np, 0.), adh(np, 0.);
    std::vector<std::uint8_t> coh(np, new_pair_cohesive ? 1 : 0);
    for (std::size_t p = 0; p < np; ++p)
    {
      const std::uint32_t k   = new_a[p];
      const std::uint32_t key = 2 * new_b[p] + new_wall[p];
      for (std::uint32_t s = start[k]; s < start[k + 1]; ++s)
        if (old_key[s] == key)
        {
          const std::uint32_t o = old_of[s];
          rn[p]                 = r_n[o];
          rt[p]                 = r_t[o];
          coh[p]                = cohesive[o];
          break;
        }
      const double m_other = new_wall[p]
                               ? std::numeric_limits<double>::infinity()
                               : disks.mass[new_b[p]];
      adh[p]               = adhesion_rule.force(disks.mass[k], m_other);
    }

    // The strips of the partition, and the pairs' tasks and colours.
    std::vector<std::uint8_t> side;
    split(disks, partition, side);
    // Slots: strip 0, then strip 1 and so on, each in the cell order of
    // detection.
    slot_of.resize(n);
    {
      std::vector<std::uint32_t> first(strips + 1, 0);
      for (std::size_t k = 0; k < n; ++k)
        ++first[side[k] + 1];
      for (unsigned s = 0; s < strips; ++s)
        first[s + 1] += first[s];
      for (std::size_t s = 0; s < n; ++s)
        slot_of[cell_disks[s]] = first[side[cell_disks[s]]]++;
    }
    std::vector<std::uint8_t> block, colour_of;
    colour(side, block, colour_of);
    // Counting sort by (task, colour).
    const unsigned             n_tasks = tasks.size();
    std::vector<std::uint32_t> count(n_tasks * 64 + 1, 0);
    for (std::size_t p = 0; p < np; ++p)
      ++count[block[p] * 64 + colour_of[p] + 1];
    segments.clear();
    n_colours.assign(n_tasks, 0);
    for (unsigned key = 0; key < n_tasks * 64; ++key)
    {
      if (count[key + 1] > 0)
      {
        segments.push_back(
          {key / 64, key % 64, count[key], count[key] + count[key + 1]});
        ++n_colours[key / 64];
      }
      count[key + 1] += count[key];
    }
    a.resize(np);
    b.resize(np);
    wall.resize(np);
    r_n.resize(np);
    r_t.resize(np);
    cohesive.resize(np);
    adhesion.resize(np);
    for (std::size_t p = 0; p < np; ++p)
    {
      const std::uint32_t q = count[block[p] * 64 + colour_of[p]]++;
      a[q]                  = new_a[p];
      b[q]                  = new_b[p];
      wall[q]               = new_wall[p];
      r_n[q]                = rn[p];
      r_t[q]                = rt[p];
      cohesive[q]           = coh[p];
      adhesion[q]           = adh[p];
    }
    // W_nn = 1/m_i + 1/m_j, W_tt = W_nn + R_i^2/I_i + R_j^2/I_j (3 W_nn
    // for two free disks, W_nn for locked rotations); a wall adds nothing.
    wnn.resize(np);
    wtt.resize(np);
    inv_wnn.resize(np);
    inv_wtt.resize(np);
    for (std::size_t q = 0; q < np; ++q)
    {
      const std::uint32_t i = a[q], j = b[q];
      double              w_n = disks.inv_mass[i];
      double w_t = disks.radius[i] * disks.radius[i] * disks.inv_inertia[i];
      if (!wall[q])
      {
        w_n += disks.inv_mass[j];
        w_t += disks.radius[j] * disks.radius[j] * disks.inv_inertia[j];
      }
      wnn[q]     = w_n;
      wtt[q]     = w_n + w_t;
      inv_wnn[q] = 1. / wnn[q];
      inv_wtt[q] = 1. / wtt[q];
    }
  }
} // namespace slump::dem
