#include <deal.II/base/numbers.h>

#include <slump/fem/rupture_line.h>

#include <Eigen/Dense>

#include <cmath>

namespace slump::fem
{
  RuptureLine fit_rupture_line(const std::vector<double> &row_heights,
                               const unsigned int         nx,
                               const double               dx,
                               const std::function<bool(unsigned int)> &moved)
  {
    std::vector<double> xs, ys;
    for (unsigned int j = 0; j < row_heights.size(); ++j)
    {
      unsigned int first_moving = nx;
      for (unsigned int i = 0; i < nx; ++i)
        if (moved(j * nx + i))
        {
          first_moving = i;
          break;
        }
      // A boundary inside the column: static points on the axis side and
      // moving ones beyond.
      if (first_moving == 0 || first_moving == nx)
        continue;
      xs.push_back(first_moving * dx); // edge between static and moving
      ys.push_back(row_heights[j]);
    }
    RuptureLine line;
    line.rows = xs.size();
    if (xs.size() < 3)
      return line;
    // Least squares x = a + s y (Eigen's Householder QR of the design
    // matrix [1, y_k]); rows at one height only fit no line.
    Eigen::MatrixXd A(xs.size(), 2);
    Eigen::VectorXd b(xs.size());
    for (unsigned int k = 0; k < xs.size(); ++k)
      A(k, 0) = 1., A(k, 1) = ys[k], b(k) = xs[k];
    const auto qr = A.colPivHouseholderQr();
    if (qr.rank() < 2)
      return line;
    const Eigen::Vector2d fit = qr.solve(b);
    line.intercept            = fit(0);
    line.slope                = fit(1);
    if (!(line.slope < 0.))
      return line; // not a line rising towards the axis
    line.measurable = true;
    line.angle_deg  = std::atan(-1. / line.slope) * 180. / dealii::numbers::PI;
    return line;
  }
} // namespace slump::fem
