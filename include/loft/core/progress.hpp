/// \file
/// \brief The progress/cancel callback type that long computations accept.
#ifndef LOFT_CORE_PROGRESS_HPP
#define LOFT_CORE_PROGRESS_HPP

#include <functional>
#include <string>

#include "loft/core/error.hpp"

namespace loft {

/// Progress callback: called with the name of the running stage (e.g. `"vipss.init"`) and the
/// fraction of that stage done, in [0, 1]. Return `true` to go on, `false` to cancel; a cancelled
/// computation throws `loft::Cancelled`. An empty callback costs nothing. loft never prints.
using ProgressCallback = std::function<bool(const std::string& stage, double fraction)>;

/// Calls `callback(stage, fraction)` if it is set and throws `loft::Cancelled` if it asks to stop.
inline void report_progress(const ProgressCallback& callback, const std::string& stage,
                            double fraction) {
  if (callback && !callback(stage, fraction)) throw Cancelled(stage);
}

}  // namespace loft

#endif  // LOFT_CORE_PROGRESS_HPP
