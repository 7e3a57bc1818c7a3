#pragma once
// g2o's text format for pose graphs (what users of the reference implementation asked for):
//   VERTEX_SE3:QUAT id x y z qx qy qz qw
//   EDGE_SE3:QUAT from to x y z qx qy qz qw I11 I12 ... I16 I22 ... I66   (upper triangle, 21 values)
// The edge's measurement is the relative pose T_from^-1 T_to; g2o orders the information
// (translation, rotation) where the project's tangent order is (rotation, translation): the blocks
// are swapped on the way out and back.
#include <iosfwd>
#include <string>
#include <variant>

#include "drivers/formats/PoseGraph.hpp"

namespace explorb::formats {

void writeG2o(std::ostream& out, const PoseGraph& g);
// Errors name the source, the line and what was expected. Edge weights are recomputed
// (dOptimality of the information); edge kinds are not in the format: Covisibility.
[[nodiscard]] std::variant<PoseGraph, std::string> readG2o(std::istream& in, const std::string& source);

}  // namespace explorb::formats
