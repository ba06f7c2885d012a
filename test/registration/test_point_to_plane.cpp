// WeightedPointToPlaneEstimation on fixed correspondences: exactness, weighting semantics, PCL parity.
#include <gtest/gtest.h>

#include <pcl/registration/transformation_estimation_point_to_plane_lls.h>

#include "scene_helpers.hpp"
#include "swicp/registration/weighted_point_to_plane.hpp"

namespace swicp::test {
namespace {

using Estimator = registration::WeightedPointToPlaneEstimation<ScanPoint, MapPoint>;

// Pairs source i <-> target stride*i (sourceFrom's sampling).
pcl::Correspondences exactPairs(std::size_t count, int stride) {
  pcl::Correspondences c;
  for (std::size_t i = 0; i < count; ++i) c.emplace_back(static_cast<int>(i), static_cast<int>(i) * stride, 0.0F);
  return c;
}

Eigen::Isometry3d estimate(const Estimator& est, const ScanCloud& src, const MapCloud& tgt,
                           const pcl::Correspondences& c) {
  Eigen::Matrix4f M;
  est.estimateRigidTransformation(src, tgt, c, M);
  return toIsometry(M);
}

class ExactPairs : public ::testing::TestWithParam<int> {};

// Exact correspondences under motions up to 10° / 2 m: Gauss-Newton reaches the true pose. The only
// error left is float storage of ~20 m coordinates (~1e-6 m), hence 1e-5 m and 1e-4°.
TEST_P(ExactPairs, RecoversLargeMotion) {
  std::mt19937 rng(static_cast<unsigned>(GetParam()));
  const MapCloud target = roomScene();
  const Eigen::Isometry3d truth = randomMotion(rng, 10.0, 2.0);
  const ScanCloud source = sourceFrom(target, truth, 3);
  Estimator est;
  const Eigen::Isometry3d T = estimate(est, source, target, exactPairs(source.size(), 3));
  EXPECT_LT((T.translation() - truth.translation()).norm(), 1e-5);
  EXPECT_LT(rotationErrorDeg(T.linear(), truth.linear()), 1e-4);
  EXPECT_LT(est.lastSolution().final_cost, 1e-8);
  EXPECT_GT(est.eigenvalues()(0), 0.0);  // a room constrains all six directions
}

INSTANTIATE_TEST_SUITE_P(RandomMotions, ExactPairs, ::testing::Range(1, 7));

TEST(WeightedPointToPlane, AllFourOverloadsAgree) {
  std::mt19937 rng(11);
  const MapCloud target = roomScene();
  const Eigen::Isometry3d truth = randomMotion(rng, 6.0, 1.0);
  const ScanCloud source = sourceFrom(target, truth, 3);
  pcl::Indices src_idx(source.size()), tgt_idx(source.size());
  MapCloud matched;
  for (std::size_t i = 0; i < source.size(); ++i) {
    src_idx[i] = static_cast<int>(i);
    tgt_idx[i] = static_cast<int>(3 * i);
    matched.push_back(target[3 * i]);
  }
  Estimator est;
  Eigen::Matrix4f a, b, c, d;
  est.estimateRigidTransformation(source, matched, a);
  est.estimateRigidTransformation(source, src_idx, matched, b);
  est.estimateRigidTransformation(source, src_idx, target, tgt_idx, c);
  est.estimateRigidTransformation(source, target, exactPairs(source.size(), 3), d);
  EXPECT_EQ(a, b);  // identical terms in identical order: bit-identical
  EXPECT_EQ(a, c);
  EXPECT_EQ(a, d);
  EXPECT_LT((toIsometry(a).translation() - truth.translation()).norm(), 1e-5);
}

TEST(WeightedPointToPlane, ZeroWeightOutliersHaveNoInfluence) {
  std::mt19937 rng(5);
  const MapCloud target = roomScene();
  const Eigen::Isometry3d truth = randomMotion(rng, 4.0, 0.5);
  const ScanCloud clean = sourceFrom(target, truth, 3);
  ScanCloud polluted = clean;
  pcl::Correspondences pairs = exactPairs(clean.size(), 3);
  std::vector<float> weights(clean.size(), 1.0F);
  std::uniform_real_distribution<float> far(-30.0F, 30.0F);
  std::uniform_int_distribution<int> any(0, static_cast<int>(target.size()) - 1);
  for (int k = 0; k < 400; ++k) {  // gross outliers matched to random targets
    polluted.push_back(ScanPoint(far(rng), far(rng), far(rng)));
    pairs.emplace_back(static_cast<int>(polluted.size()) - 1, any(rng), 0.0F);
    weights.push_back(0.0F);
  }
  Estimator est;
  const Eigen::Isometry3d reference = estimate(est, clean, target, exactPairs(clean.size(), 3));
  est.setWeights(weights);
  const Eigen::Isometry3d ignored = estimate(est, polluted, target, pairs);
  EXPECT_EQ(reference.matrix(), ignored.matrix());
  std::fill(weights.begin(), weights.end(), 1.0F);  // the same outliers with weight 1 do move the result
  est.setWeights(weights);
  const Eigen::Isometry3d moved = estimate(est, polluted, target, pairs);
  EXPECT_GT((moved.translation() - reference.translation()).norm(), 1e-2);
}

// Σ w r² means a weight of 2 is the same as counting the pair twice (PCL's weighted estimators scale the
// residual by w, i.e. square it). Noise on the targets makes the optimum depend on the weights.
TEST(WeightedPointToPlane, WeightTwoEqualsDuplicatedPair) {
  std::mt19937 rng(3);
  MapCloud target = roomScene();
  std::normal_distribution<float> noise(0.0F, 0.02F);
  for (MapPoint& p : target) p.x += noise(rng), p.y += noise(rng), p.z += noise(rng);
  const ScanCloud source = sourceFrom(roomScene(), randomMotion(rng, 3.0, 0.5), 3);
  pcl::Correspondences pairs = exactPairs(source.size(), 3);
  std::vector<float> weights(pairs.size(), 1.0F);
  pcl::Correspondences duplicated = pairs;
  for (std::size_t i = 0; i < pairs.size(); i += 4) {
    weights[i] = 2.0F;
    duplicated.push_back(pairs[i]);
  }
  Estimator weighted, plain;
  weighted.setWeights(weights);
  const Eigen::Isometry3d a = estimate(weighted, source, target, pairs);
  const Eigen::Isometry3d b = estimate(plain, source, target, duplicated);
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-9);
  EXPECT_LT(rotationErrorDeg(a.linear(), b.linear()), 1e-7);
  const Eigen::Isometry3d unweighted = estimate(plain, source, target, pairs);
  EXPECT_GT((a.translation() - unweighted.translation()).norm(), 1e-5);  // the weights did matter
}

TEST(WeightedPointToPlane, MismatchedWeightsThrow) {
  const MapCloud target = roomScene();
  const ScanCloud source = sourceFrom(target, Eigen::Isometry3d::Identity(), 3);
  Estimator est;
  est.setWeights(std::vector<float>(5, 1.0F));
  Eigen::Matrix4f M;
  EXPECT_THROW(est.estimateRigidTransformation(source, target, exactPairs(source.size(), 3), M), Error);
}

TEST(WeightedPointToPlane, NonFiniteNormalsAndPointsAreSkipped) {
  std::mt19937 rng(8);
  MapCloud target = roomScene();
  const Eigen::Isometry3d truth = randomMotion(rng, 5.0, 1.0);
  ScanCloud source = sourceFrom(target, truth, 3);
  for (std::size_t i = 0; i < source.size(); i += 10) target[3 * i].normal_x = NAN;
  source[1].x = NAN;
  Estimator est;
  const Eigen::Isometry3d T = estimate(est, source, target, exactPairs(source.size(), 3));
  EXPECT_TRUE(T.matrix().allFinite());
  EXPECT_LT((T.translation() - truth.translation()).norm(), 1e-5);
  EXPECT_LT(est.lastSolution().used_terms, source.size() - source.size() / 10 + 1);
}

// PCL's LLS solves the same small-angle linear system once and applies its solution as Euler angles;
// our single Gauss-Newton step applies it through exp() about the centroid. The linear solutions
// coincide, so the two poses differ by second-order terms: ≤ θ² in rotation and ≤ θ²·(|p|max + |c|)
// in translation, θ the motion's angle. Iterated to convergence ours is exact, PCL's is not.
TEST(WeightedPointToPlane, UniformWeightsMatchPclLinearLeastSquaresForSmallMotions) {
  std::mt19937 rng(21);
  const MapCloud target = roomScene();
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Isometry3d truth = randomMotion(rng, 1.0, 0.05);
    const ScanCloud source = sourceFrom(target, truth, 3);
    const pcl::Correspondences pairs = exactPairs(source.size(), 3);
    pcl::registration::TransformationEstimationPointToPlaneLLS<ScanPoint, MapPoint> pcl_lls;
    Eigen::Matrix4f M;
    pcl_lls.estimateRigidTransformation(source, target, pairs, M);
    const Eigen::Isometry3d theirs = toIsometry(M);
    Estimator one_step;
    one_step.setMaxIterations(1);
    const Eigen::Isometry3d ours = estimate(one_step, source, target, pairs);
    const double theta = Eigen::AngleAxisd(truth.linear()).angle();
    double max_radius = 0.0;
    for (const ScanPoint& p : source) max_radius = std::max(max_radius, static_cast<double>(p.getVector3fMap().norm()));
    const double rotation_tol = theta * theta + 1e-7;
    const double translation_tol = theta * theta * (max_radius + one_step.lastSolution().centroid.norm()) + 1e-6;
    EXPECT_LT(rotationErrorDeg(ours.linear(), theirs.linear()) * M_PI / 180.0, rotation_tol);
    EXPECT_LT((ours.translation() - theirs.translation()).norm(), translation_tol);
    Estimator converged;
    const Eigen::Isometry3d exact = estimate(converged, source, target, pairs);
    EXPECT_LE((exact.translation() - truth.translation()).norm(),
              (theirs.translation() - truth.translation()).norm() + 1e-6);
  }
}

TEST(WeightedPointToPlane, LevenbergMarquardtAlsoConverges) {
  std::mt19937 rng(17);
  const MapCloud target = roomScene();
  const Eigen::Isometry3d truth = randomMotion(rng, 10.0, 2.0);
  const ScanCloud source = sourceFrom(target, truth, 3);
  Estimator est;
  est.setLevenbergMarquardt(true);
  est.setMaxIterations(30);
  const Eigen::Isometry3d T = estimate(est, source, target, exactPairs(source.size(), 3));
  EXPECT_LT((T.translation() - truth.translation()).norm(), 1e-5);
  EXPECT_LE(est.lastSolution().final_cost, est.lastSolution().initial_cost);
}

TEST(WeightedPointToPlane, NoUsableTermGivesIdentity) {
  const MapCloud target = roomScene();
  const ScanCloud source = sourceFrom(target, Eigen::Isometry3d::Identity(), 3);
  Estimator est;
  est.setWeights(std::vector<float>(source.size(), 0.0F));
  Eigen::Matrix4f M;
  est.estimateRigidTransformation(source, target, exactPairs(source.size(), 3), M);
  EXPECT_EQ(M, Eigen::Matrix4f::Identity());
  EXPECT_FALSE(est.lastSolution().valid);
}

}  // namespace
}  // namespace swicp::test

namespace swicp::test {
namespace {

/// Root-mean-square error of the translation over `draws` solves of the room with Gaussian noise of
/// `noise` m along each normal, and the mean predicted translation_sigma. Half the terms weigh 0.2, so
/// the prediction cannot lean on the weights being inverse variances.
std::pair<double, double> scatterAndPrediction(double noise, int draws) {
  const MapCloud room = roomScene();
  std::vector<float> target, normals, weights;
  for (std::size_t i = 0; i < room.size(); ++i) {
    const auto& q = room[i];
    target.insert(target.end(), {q.x, q.y, q.z});
    normals.insert(normals.end(), {q.normal_x, q.normal_y, q.normal_z});
    weights.push_back(i % 2 == 0 ? 1.0F : 0.2F);
  }
  std::mt19937 rng(5);
  std::normal_distribution<float> gauss(0.0F, static_cast<float>(noise));
  double squared_error = 0.0;
  double predicted = 0.0;
  for (int d = 0; d < draws; ++d) {
    std::vector<float> source = target;
    for (std::size_t i = 0; i < room.size(); ++i) {
      const float e = gauss(rng);
      for (int k = 0; k < 3; ++k) source[3 * i + k] += e * normals[3 * i + k];
    }
    const registration::PointToPlaneTerms terms{room.size(), source.data(), target.data(), normals.data(),
                                                weights.data()};
    const auto solution = registration::solvePointToPlane(terms, {});
    // The translation the solver estimates is the weighted centroid's displacement.
    squared_error += (solution.increment * solution.centroid - solution.centroid).squaredNorm();
    predicted += solution.translation_sigma;
  }
  return {std::sqrt(squared_error / draws), predicted / draws};
}

// The predicted 1-sigma translation error is what is used to choose the point density
// (odometry.target_precision), so it has to match the actual scatter: over 300 noise draws the RMS error
// is known to about 2.5 % (900 squared components), the prediction is held to 10 %.
TEST(PointToPlaneSolver, PredictedTranslationSigmaMatchesTheScatterOfNoisySolves) {
  for (const double noise : {0.005, 0.03}) {
    const auto [scatter, predicted] = scatterAndPrediction(noise, 300);
    EXPECT_NEAR(predicted / scatter, 1.0, 0.1)
        << "noise " << noise << " m: scatter " << scatter << " m, predicted " << predicted << " m";
  }
}

TEST(PointToPlaneSolver, TranslationSigmaIsInfiniteWhenADirectionIsUnconstrained) {
  // One plane: translation within it is free.
  std::vector<float> source, target, normals;
  for (int i = 0; i < 50; ++i) {
    const float x = static_cast<float>(i % 7), y = static_cast<float>(i / 7);
    target.insert(target.end(), {x, y, 0.0F});
    source.insert(source.end(), {x, y, 0.01F});
    normals.insert(normals.end(), {0.0F, 0.0F, 1.0F});
  }
  const registration::PointToPlaneTerms terms{50, source.data(), target.data(), normals.data(), nullptr};
  EXPECT_TRUE(std::isinf(registration::solvePointToPlane(terms, {}).translation_sigma));
}

}  // namespace
}  // namespace swicp::test
