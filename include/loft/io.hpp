/// \file
/// \brief The io module: point files (`.xyz`, `.ply`), meshes (`.ply`, `.obj`) and polylines
/// (`.obj`, `.svg`), topology constraints (protocol files). See docs/formats.md.
#ifndef LOFT_IO_HPP
#define LOFT_IO_HPP

#include "loft/io/contour.hpp"
#include "loft/io/obj.hpp"
#include "loft/io/ply.hpp"
#include "loft/io/svg.hpp"
#include "loft/io/topology_protocol.hpp"
#include "loft/io/xyz.hpp"

#endif  // LOFT_IO_HPP
