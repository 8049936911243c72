// Maps the simulator's feature schema (utm/feature_schema.h) onto xai::FeatureInfo.
#pragma once

#include <vector>

#include "utm/feature_schema.h"
#include "xai/feature_info.h"

namespace utm::xai {

/// {name, group} of every schema entry, in observation order.
std::vector<FeatureInfo> fromSchema(const std::vector<utm::Feature>& schema);

}  // namespace utm::xai
