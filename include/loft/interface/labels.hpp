/// \file
/// \brief Former place of `loft::labels`, now `loft/core/labels.hpp` (below both the interface
/// and the topology module, docs/concepts.md section 8). Kept so that existing includes still
/// compile.
#ifndef LOFT_INTERFACE_LABELS_HPP
#define LOFT_INTERFACE_LABELS_HPP

#include "loft/core/labels.hpp"

#endif  // LOFT_INTERFACE_LABELS_HPP
