// The one translation unit that compiles PCL's templated search structures for swicp's point types.
// Debian's precompiled PCL only covers PCL's own types; including these impl/ headers everywhere (or
// defining PCL_NO_PRECOMPILE) would cost ~15 s per translation unit, so they are confined here.
#include <pcl/impl/pcl_base.hpp>
#include <pcl/kdtree/impl/kdtree_flann.hpp>
#include <pcl/search/impl/kdtree.hpp>
#include <pcl/search/impl/search.hpp>

#include "swicp/core/point_types.hpp"

template class pcl::PCLBase<swicp::ScanPoint>;
template class pcl::PCLBase<swicp::MapPoint>;
template class pcl::KdTreeFLANN<swicp::ScanPoint>;
template class pcl::KdTreeFLANN<swicp::MapPoint>;
template class pcl::search::Search<swicp::ScanPoint>;
template class pcl::search::Search<swicp::MapPoint>;
template class pcl::search::KdTree<swicp::ScanPoint>;
template class pcl::search::KdTree<swicp::MapPoint>;
