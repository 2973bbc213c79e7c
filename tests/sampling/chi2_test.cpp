// The chi-square helper itself, against closed forms and table values.
#include "sampling/chi2.h"

#include <gtest/gtest.h>

namespace obscura::test {
namespace {

TEST(Chi2Helper, TwoDegreesOfFreedomIsExponential) {
  for (double x : {0.1, 1.0, 3.0, 10.0, 40.0}) EXPECT_NEAR(chi2_survival(x, 2), std::exp(-x / 2), 1e-12);
}

TEST(Chi2Helper, TableValues) {
  // Upper 5% and 0.1% critical values from standard tables.
  EXPECT_NEAR(chi2_survival(3.841459, 1), 0.05, 1e-6);
  EXPECT_NEAR(chi2_survival(18.307038, 10), 0.05, 1e-6);
  EXPECT_NEAR(chi2_survival(29.588298, 10), 0.001, 1e-7);
  EXPECT_NEAR(chi2_survival(232.911, 199), 0.05, 1e-4);
  EXPECT_NEAR(chi2_cdf(199, 199) + chi2_survival(199, 199), 1.0, 1e-12);
}

TEST(Chi2Helper, PerfectFitAndImpossibleBin) {
  const Chi2Result fit = chi2_test({10, 20, 30}, {10, 20, 30});
  EXPECT_EQ(fit.statistic, 0);
  EXPECT_EQ(fit.dof, 2);
  EXPECT_NEAR(fit.p_value, 1.0, 1e-12);
  EXPECT_EQ(chi2_test({10, 1}, {11, 0}).p_value, 0.0);
}

TEST(Chi2Helper, PoolsSmallBins) {
  const Chi2Result r = chi2_test({50, 50, 1, 2}, {50, 50, 2, 1});
  EXPECT_EQ(r.dof, 2);  // the two small bins pool into one
  EXPECT_NEAR(r.statistic, 0, 1e-12);
}

}  // namespace
}  // namespace obscura::test
