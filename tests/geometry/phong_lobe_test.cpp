// The glossy lobe (geometry/phong_lobe.h): sample() follows pdf() (chi-square against pdf()
// integrated over bins), pdf() is eval() up to its constant, the sample weight is eval cos / pdf,
// and the directional albedo is 1 at normal incidence and at most 1 everywhere (furnace), by two
// independent estimates (the lobe's own sampling and uniform hemisphere sampling).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/frame.h"
#include "geometry/phong_lobe.h"
#include "sampling/chi2.h"
#include "sampling/sampler.h"

namespace obscura {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
const Vec3 kNormal = normalize(Vec3(0.3f, 1.0f, -0.2f));

// wo at `theta` degrees from kNormal.
Vec3 outgoing(float theta_degrees) {
  const float t = theta_degrees * float(std::numbers::pi) / 180;
  return normalize(Frame(kNormal).to_world(Vec3(std::sin(t), 0, std::cos(t))));
}

double azimuth01(Vec3 local) {
  double phi = std::atan2(double{local.y}, double{local.x});
  if (phi < 0) phi += kTwoPi;
  return std::min(phi / kTwoPi, std::nextafter(1.0, 0.0));
}

// Bins on the sphere in the frame of the mirror direction r: kRings rings equal in
// cos(alpha)^(e + 1) over alpha < 90 degrees (narrow where the lobe is dense), one bin for the
// hemisphere behind r, and kSectors azimuth sectors. Expected counts integrate pdf() over each bin
// (midpoints in cos(alpha) and phi), so the test compares sample() with pdf(), not with the
// formula the sampler inverts.
TEST(PhongLobe, SamplesFollowThePdfChiSquare) {
  constexpr int kRings = 12, kSectors = 16, kSub = 800;  // the first ring spans most of cos(alpha)
  const uint32_t n = 240000;
  const auto sampler = make_sampler("random", n, 99);
  for (float exponent : {1.0f, 8.0f, 120.0f}) {
    for (float theta : {0.0f, 40.0f, 80.0f}) {
      const PhongLobe lobe(exponent);
      const Vec3 wo = outgoing(theta), r = reflect(wo, kNormal);
      const Frame frame(r);
      auto ring_edge = [&](int i) { return std::pow(double(i) / kRings, 1.0 / (exponent + 1)); };  // cos(alpha)
      auto bin_of = [&](Vec3 w) {
        const Vec3 l = frame.to_local(w);
        const int sector = std::min(kSectors - 1, int(azimuth01(l) * kSectors));
        if (l.z <= 0) return kRings * kSectors + sector;
        const double t = std::pow(double(l.z), exponent + 1);
        return std::min(kRings - 1, int(t * kRings)) * kSectors + sector;
      };
      std::vector<double> observed((kRings + 1) * kSectors, 0);
      for (uint32_t k = 0; k < n; ++k) observed[bin_of(lobe.sample(wo, kNormal, sampler->get_2d(k, k, Dim::BsdfDirection)))] += 1;
      auto expected_counts = [&](const PhongLobe& model) {
        std::vector<double> expected(observed.size(), 0);
        for (int ring = 0; ring <= kRings; ++ring) {
          const double c0 = ring < kRings ? ring_edge(ring) : -1.0, c1 = ring < kRings ? ring_edge(ring + 1) : 0.0;
          for (int sector = 0; sector < kSectors; ++sector) {
            double integral = 0;
            for (int a = 0; a < kSub; ++a) {
              const double c = c0 + (c1 - c0) * (a + 0.5) / kSub, s = std::sqrt(std::max(0.0, 1 - c * c));
              for (int b = 0; b < 2; ++b) {
                const double phi = kTwoPi * (sector + (b + 0.5) / 2) / kSectors;
                const Vec3 w = frame.to_world(Vec3(float(s * std::cos(phi)), float(s * std::sin(phi)), float(c)));
                integral += model.pdf(wo, normalize(w), kNormal);
              }
            }
            expected[ring * kSectors + sector] = n * integral * (c1 - c0) / kSub * (kTwoPi / kSectors) / 2;
          }
        }
        return expected;
      };
      const std::vector<double> expected = expected_counts(lobe);
      double total = 0;
      for (double e : expected) total += e;
      EXPECT_NEAR(total / n, 1.0, 2e-3) << "pdf() integrates to 1; exponent " << exponent << " theta " << theta;
      const test::Chi2Result result = test::chi2_test(observed, expected);
      EXPECT_GT(result.p_value, 1e-4) << "exponent " << exponent << " theta " << theta << " chi2 " << result.statistic
                                      << " dof " << result.dof;
      // It can fail: the same samples against the pdf of an exponent 5 % off.
      const std::vector<double> wrong = expected_counts(PhongLobe(exponent * 1.05f));
      EXPECT_LT(test::chi2_test(observed, wrong).p_value, 1e-4) << "exponent " << exponent << " theta " << theta;
    }
  }
}

TEST(PhongLobe, PdfIsEvalUpToItsConstantAndTheWeightIsEvalCosOverPdf) {
  const auto sampler = make_sampler("random", 1000, 3);
  for (float exponent : {1.0f, 20.0f, 500.0f}) {
    const PhongLobe lobe(exponent);
    for (float theta : {0.0f, 30.0f, 70.0f, 89.0f}) {
      const Vec3 wo = outgoing(theta);
      int above = 0;
      for (uint32_t k = 0; k < 1000; ++k) {
        const Vec3 wi = lobe.sample(wo, kNormal, sampler->get_2d(k, k, Dim::BsdfDirection));
        const float pdf = lobe.pdf(wo, wi, kNormal), f = lobe.eval(wo, wi, kNormal), cos_i = dot(wi, kNormal);
        if (cos_i <= 0) {
          EXPECT_EQ(f, 0.0f) << "no reflection below the surface";
          continue;
        }
        ++above;
        ASSERT_GT(pdf, 0.0f);
        EXPECT_NEAR(f / pdf, (exponent + 2) / (exponent + 1), 1e-4 * (exponent + 2) / (exponent + 1));
        EXPECT_NEAR(lobe.sample_weight(wi, kNormal), f * cos_i / pdf, 1e-4);
      }
      EXPECT_GT(above, 0);
    }
  }
}

// Directional albedo a(wo) = integral of f cos over the hemisphere, estimated twice: by the lobe's
// sampling (mean sample weight) and by uniform hemisphere sampling of eval() (an independent
// check of eval against sample). Normal incidence reflects exactly ks = 1; no direction more.
TEST(PhongLobe, AlbedoIsOneAtNormalIncidenceAndNeverAboveOne) {
  const uint32_t n = 400000;
  const auto sampler = make_sampler("random", n, 5);
  const Frame normal_frame(kNormal);
  for (float exponent : {1.0f, 10.0f, 100.0f}) {
    const PhongLobe lobe(exponent);
    double previous = 2;
    for (float theta : {0.0f, 30.0f, 60.0f, 80.0f, 89.5f}) {
      const Vec3 wo = outgoing(theta);
      double sum = 0, sum2 = 0, usum = 0, usum2 = 0;
      for (uint32_t k = 0; k < n; ++k) {
        const Vec3 wi = lobe.sample(wo, kNormal, sampler->get_2d(k, k, Dim::BsdfDirection));
        const double w = dot(wi, kNormal) > 0 ? lobe.sample_weight(wi, kNormal) : 0.0;
        sum += w, sum2 += w * w;
        // Uniform hemisphere: pdf 1 / (2 pi).
        const Vec2 u = sampler->get_2d(k, k, Dim::LightPoint);
        const float z = u.x, s = std::sqrt(std::max(0.0f, 1 - z * z)), phi = float(kTwoPi) * u.y;
        const Vec3 wu = normal_frame.to_world(Vec3(s * std::cos(phi), s * std::sin(phi), z));
        const double v = lobe.eval(wo, wu, kNormal) * z * kTwoPi;
        usum += v, usum2 += v * v;
      }
      const double mean = sum / n, error = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
      const double umean = usum / n, uerror = std::sqrt(std::max(0.0, usum2 / n - umean * umean) / n);
      const std::string where = "exponent " + std::to_string(exponent) + " theta " + std::to_string(theta);
      EXPECT_LE(mean, 1.0 + 4.5 * error) << where;
      EXPECT_NEAR(mean, umean, 4.5 * std::hypot(error, uerror)) << where;
      if (theta == 0) EXPECT_NEAR(mean, 1.0, 4.5 * error + 1e-5) << where;
      EXPECT_LT(mean, previous + 4.5 * error) << "the albedo falls towards grazing; " << where;
      previous = mean;
    }
  }
}

}  // namespace
}  // namespace obscura
