#pragma once
// swicp point types. Both carry the dataset's raw semantic id (low 16 bits of a .label word) and the
// probability the segmentation network gave it, so every PCL algorithm that copies points keeps them.
#include <cstdint>

#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

namespace swicp {

/// A scan return: position (sensor frame), remission, semantic label, label probability and the
/// return's time offset within the sweep in seconds (0 when the dataset gives none).
struct EIGEN_ALIGN16 ScanPoint {
  PCL_ADD_POINT4D;
  float intensity = 0.0F;
  std::uint32_t label = 0;
  float probability = 1.0F;
  float time = 0.0F;

  ScanPoint() {
    data[0] = data[1] = data[2] = 0.0F;
    data[3] = 1.0F;
  }
  ScanPoint(float px, float py, float pz, float i = 0.0F, std::uint32_t l = 0, float p = 1.0F)
      : intensity(i), label(l), probability(p) {
    data[0] = px;
    data[1] = py;
    data[2] = pz;
    data[3] = 1.0F;
  }
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

/// A local-map point (world frame): what ICP needs (normal, planarity) and what the weights need
/// (fused label and probability, how often the point was re-observed, when it was last seen).
struct EIGEN_ALIGN16 MapPoint {
  PCL_ADD_POINT4D;
  PCL_ADD_NORMAL4D;
  float intensity = 0.0F;
  std::uint32_t label = 0;
  float probability = 1.0F;
  float planarity = 0.0F;          // 1 - λ_min/λ_mid style score in [0,1]; 0 = no normal yet
  std::uint32_t observations = 0;  // frames in which this voxel was hit (stability γ)
  std::uint32_t last_seen = 0;     // frame index of the last observation
  float curvature = 0.0F;          // λ_min / Σλ of the local PCA
  float reserved = 0.0F;

  MapPoint() {
    data[0] = data[1] = data[2] = 0.0F;
    data[3] = 1.0F;
    data_n[0] = data_n[1] = data_n[2] = data_n[3] = 0.0F;
  }
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

}  // namespace swicp

POINT_CLOUD_REGISTER_POINT_STRUCT(swicp::ScanPoint,
                                  (float, x, x)(float, y, y)(float, z, z)(float, intensity, intensity)(
                                      std::uint32_t, label, label)(float, probability, probability)(float, time, time))

POINT_CLOUD_REGISTER_POINT_STRUCT(
    swicp::MapPoint,
    (float, x, x)(float, y, y)(float, z, z)(float, normal_x, normal_x)(float, normal_y, normal_y)(
        float, normal_z, normal_z)(float, intensity, intensity)(std::uint32_t, label, label)(float, probability,
                                                                                             probability)(
        float, planarity, planarity)(std::uint32_t, observations, observations)(std::uint32_t, last_seen,
                                                                                last_seen)(float, curvature, curvature))
