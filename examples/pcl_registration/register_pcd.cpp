// Registers source.pcd onto target.pcd with swicp::SemanticICP, exactly as one would with
// pcl::IterativeClosestPoint. Both files may carry swicp's label/probability fields or be plain x y z;
// target normals are estimated when the file has none. Prints the transform and the fitness score.
#include <iostream>

#include <pcl/io/pcd_io.h>

#include "swicp/registration/semantic_icp.hpp"
#include "swicp/registration/target_normals.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: register_pcd SOURCE.pcd TARGET.pcd\n";
    return 2;
  }
  auto source = std::make_shared<pcl::PointCloud<swicp::ScanPoint>>();
  pcl::PointCloud<swicp::ScanPoint> target_scan;
  if (pcl::io::loadPCDFile(argv[1], *source) != 0 || pcl::io::loadPCDFile(argv[2], target_scan) != 0) {
    std::cerr << "register_pcd: cannot read " << argv[1] << " or " << argv[2] << "\n";
    return 1;
  }
  auto target = std::make_shared<pcl::PointCloud<swicp::MapPoint>>(swicp::registration::toMapCloud(target_scan));

  swicp::SemanticICP<swicp::ScanPoint> icp;
  icp.setInputSource(source);
  icp.setInputTarget(target);  // builds the KD-tree, estimates normals when the cloud has none
  icp.setMaxCorrespondenceDistance(1.0);
  icp.setMaximumIterations(50);
  pcl::PointCloud<swicp::ScanPoint> aligned;
  icp.align(aligned);

  std::cout << "converged: " << std::boolalpha << icp.hasConverged() << "\n"
            << "fitness: " << icp.getFitnessScore() << "\n"
            << "transform:\n"
            << icp.getFinalTransformation() << "\n";
  return icp.hasConverged() ? 0 : 1;
}
