#include "diagnosis/fault_report.h"

namespace suspension::diagnosis {

const char* health_name(Health health) {
  switch (health) {
    case Health::kOk:
      return "OK";
    case Health::kDegraded:
      return "DEGRADED";
    case Health::kFailSafe:
      return "FAIL_SAFE";
    case Health::kLost:
      return "LOST";
  }
  return "?";
}

double severity_value(Severity severity) {
  switch (severity) {
    case Severity::kInfo:
      return 0.3;
    case Severity::kWarning:
      return 0.6;
    case Severity::kCritical:
      return 1.0;
  }
  return 1.0;
}

}  // namespace suspension::diagnosis
