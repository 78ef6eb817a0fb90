/// \file
/// \brief Umbrella header of the topology module: simplicial complexes, vertex links and their
/// contractibility, per-label topology, ray sampling of the offset space, enumeration (also with
/// boundary loops, as the cross-section cells need).
#ifndef LOFT_TOPOLOGY_HPP
#define LOFT_TOPOLOGY_HPP

#include "loft/topology/enumerate_topologies.hpp"
#include "loft/topology/label_topology.hpp"
#include "loft/topology/link.hpp"
#include "loft/topology/loop_topologies.hpp"
#include "loft/topology/ray_sampling.hpp"
#include "loft/topology/simplicial_complex.hpp"
#include "loft/topology/topology_component.hpp"

#endif  // LOFT_TOPOLOGY_HPP
