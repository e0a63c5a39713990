#pragma once
// Plain value types shared by every module. No image, file or library types here.

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace stipple {

struct Point2 {
  double x = 0;
  double y = 0;
};

/// A sample: a point and the radius of its disk, r = r(x) of the sizing field at the point.
struct Sample {
  double x = 0;
  double y = 0;
  double r = 0;
};

/// The closed rectangle [0, width] x [0, height]. Coordinates have their origin top-left
/// (y grows downwards), which only matters to image code; the geometry is symmetric.
struct Domain {
  double width = 0;
  double height = 0;

  double area() const { return width * height; }
  bool contains(double x, double y) const {
    return x >= 0 && y >= 0 && x <= width && y <= height;
  }
};

/// An axis-aligned box [x0, x1] x [y0, y1].
struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// A caller's mistake (bad argument, bad input). Internal invariants are asserted instead;
/// only app/ turns these into messages and exit codes.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Progress of a long computation: `done` out of `total` units of work (total may grow).
/// Called from the computing thread, at most a few hundred times per run.
using ProgressCallback = std::function<void(double fraction)>;

}  // namespace stipple
