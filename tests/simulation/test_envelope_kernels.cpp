// The envelope's float kernel (src/simulation/src/envelope_kernels.h) against a double
// reference, at station, step and mode counts that hit every tile edge and remainder. A
// reordered float sum stays within a few ulp (2^-24) of the sum of the absolute values of its
// terms (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., eq. 4.4).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "envelope_kernels.h"

namespace {

TEST(EnvelopeKernels, RowsDotColumnsIsTheProductOfTheStationRowsAndTheStates) {
  std::mt19937 g(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int n : {1, 7, 16, 17, 33, 874})
    for (int rows : {1, 4, 5, 201})
      for (int cols : {1, 3, 64}) {
        const long ldr = n + 2, ldq = n + 1, ldo = rows + 3;
        std::vector<float> R(static_cast<std::size_t>(ldr * rows)),
            Q(static_cast<std::size_t>(ldq * cols)), zeros(static_cast<std::size_t>(n), 0.0f);
        for (float& x : R) x = u(g);
        for (float& x : Q) x = u(g);
        std::vector<double> out(static_cast<std::size_t>(ldo * cols), -7.0);
        vbi::simulation::kernels::rows_dot_columns(n, rows, R.data(), ldr, cols, Q.data(), ldq,
                                                   zeros.data(), out.data(), ldo);
        for (int j = 0; j < cols; ++j) {
          for (int i = 0; i < rows; ++i) {
            double ref = 0, mag = 0;
            for (int m = 0; m < n; ++m) {
              ref += static_cast<double>(R[i * ldr + m]) * Q[j * ldq + m];
              mag += std::abs(static_cast<double>(R[i * ldr + m]) * Q[j * ldq + m]);
            }
            ASSERT_NEAR(out[j * ldo + i], ref, 32 * 6e-8 * mag)
                << n << " modes, station " << i << ", step " << j;
          }
          // Beyond the stations the output is untouched.
          for (long i = rows; i < ldo; ++i) ASSERT_EQ(out[j * ldo + i], -7.0);
        }
      }
}

}  // namespace
