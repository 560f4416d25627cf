#include <s4c/controller/common.h>

#include <cstdio>

namespace s4c {

std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

const char* ToString(Status s) noexcept {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kBadSize:
      return "bad size";
    case Status::kNotFinite:
      return "not finite";
    case Status::kLimit:
      return "limit";
    case Status::kLinkLost:
      return "link lost";
    case Status::kFault:
      return "fault";
  }
  return "unknown";
}

}  // namespace s4c
