#include "fdslam/map/tsdf_config.hpp"

#include "fdslam/map/tsdf_fields.hpp"

namespace fdslam::map {

void TsdfConfig::validate(const std::string& what) const {
  validate_fields(what, *this, [](auto& io, TsdfConfig& c) { visit_all(io, c); });
}

}  // namespace fdslam::map
