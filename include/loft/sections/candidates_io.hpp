/// \file
/// \brief Saving and loading the candidates of all cells (`CellCandidates`), so that the
/// selection can run again without re-enumerating (the published program's `-s/-t`). A line
/// based text format, documented in docs/sections.md ("Candidate file").
#ifndef LOFT_SECTIONS_CANDIDATES_IO_HPP
#define LOFT_SECTIONS_CANDIDATES_IO_HPP

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "loft/core/error.hpp"
#include "loft/sections/cell_candidates.hpp"

namespace loft {

/// Writes the candidates of all cells:
/// ```
/// loft-cell-candidates 1
/// cells N
/// cell ID labels K l_0 .. l_{K-1} loops M candidates C
/// loop LABEL S s_0 .. s_{S-1}                       (M lines; LABEL cell-local, s global ids)
/// candidate RANK SCORE FALLBACK offset c_0 .. c_{K-1}   (C blocks, RANK = 0, 1, ...)
/// label I P [closed C g_0 .. g_{C-1}]                 (K lines per candidate, I = 0..K-1)
/// patch EULER N loop_0 .. loop_{N-1}                 (P lines after each label line)
/// end
/// ```
/// `closed` (only written when the label has closed components, i.e. for some fallbacks) lists
/// `CellCandidate::closed_genera`, ascending. Scores and offsets are written with 17 significant
/// digits, so they read back exactly.
inline void write_cell_candidates(std::ostream& out, const std::vector<CellCandidates>& cells) {
  char buf[64];
  auto num = [&](double x) {
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return std::string(buf);
  };
  out << "loft-cell-candidates 1\ncells " << cells.size() << "\n";
  for (const auto& c : cells) {
    out << "cell " << c.cell << " labels " << c.labels.size();
    for (int l : c.labels) out << ' ' << l;
    out << " loops " << c.loops.size() << " candidates " << c.candidates.size() << "\n";
    for (const auto& l : c.loops) {
      out << "loop " << l.label << ' ' << l.segments.size();
      for (int s : l.segments) out << ' ' << s;
      out << "\n";
    }
    for (const auto& k : c.candidates) {
      out << "candidate " << k.rank << ' ' << num(k.score) << ' ' << (k.fallback ? 1 : 0)
          << " offset";
      for (Eigen::Index i = 0; i < k.offset.size(); ++i) out << ' ' << num(k.offset(i));
      out << "\n";
      for (std::size_t i = 0; i < k.patches.size(); ++i) {
        out << "label " << i << ' ' << k.patches[i].size();
        const auto& cl = k.closed_of(int(i));
        if (!cl.empty()) {
          out << " closed " << cl.size();
          for (int g : cl) out << ' ' << g;
        }
        out << "\n";
        for (const auto& p : k.patches[i]) {
          out << "patch " << p.euler << ' ' << p.loops.size();
          for (int l : p.loops) out << ' ' << l;
          out << "\n";
        }
      }
    }
  }
  out << "end\n";
}

/// Writes the candidates to a file (see the stream version for the format).
/// \throws loft::IoError if the file cannot be written
inline void write_cell_candidates(const std::string& file,
                                  const std::vector<CellCandidates>& cells) {
  std::ofstream f(file);
  if (!f) throw IoError(file, 0, "cannot open the file for writing");
  write_cell_candidates(f, cells);
  if (!f) throw IoError(file, 0, "write failed");
}

/// Reads candidates written by `write_cell_candidates`, checking every count and range: labels
/// ascending, loop labels in [0, K), ranks in order, K offsets and K label blocks per
/// candidate, patch loops ascending, in range and of the patch's label, closed genera >= 0 and
/// ascending.
/// \param name the file name used in errors
/// \throws loft::IoError naming `name:line` and what is wrong
inline std::vector<CellCandidates> read_cell_candidates(std::istream& in, const std::string& name) {
  long lineno = 0;
  std::string line;
  std::istringstream ls;
  auto fail = [&](const std::string& what) -> void { throw IoError(name, lineno, what); };
  auto next = [&](const char* keyword) {
    for (;;) {
      if (!std::getline(in, line)) {
        ++lineno;
        fail(std::string("unexpected end of file, expected '") + keyword + "'");
      }
      ++lineno;
      if (line.find_first_not_of(" \t\r") != std::string::npos) break;
    }
    ls.clear();
    ls.str(line);
    std::string k;
    ls >> k;
    if (k != keyword) fail("expected '" + std::string(keyword) + "', found '" + k + "'");
  };
  auto integer = [&](const char* what, long lo, long hi) {
    long v;
    if (!(ls >> v)) fail(std::string("expected an integer (") + what + ")");
    if (v < lo || v > hi)
      fail(std::string(what) + " " + std::to_string(v) + " out of range [" + std::to_string(lo) +
           ", " + std::to_string(hi) + "]");
    return int(v);
  };
  auto real = [&](const char* what) {
    std::string tok;
    if (!(ls >> tok)) fail(std::string("expected a number (") + what + ")");
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != 0 || !std::isfinite(v))
      fail(std::string("bad number '") + tok + "' (" + what + ")");
    return v;
  };
  auto word = [&](const char* w) {
    std::string k;
    if (!(ls >> k) || k != w) fail(std::string("expected '") + w + "'");
  };
  auto done = [&]() {
    std::string extra;
    if (ls >> extra) fail("unexpected '" + extra + "' at the end of the line");
  };
  const long big = 1 << 30;
  next("loft-cell-candidates");
  if (integer("version", 0, big) != 1) fail("unsupported version (1 expected)");
  done();
  next("cells");
  const int nc = integer("cell count", 0, big);
  done();
  std::vector<CellCandidates> out;
  for (int c = 0; c < nc; ++c) {
    CellCandidates cc;
    next("cell");
    cc.cell = integer("cell id", 0, big);
    word("labels");
    const int K = integer("label count", 1, 1 << 16);
    for (int i = 0; i < K; ++i) {
      cc.labels.push_back(integer("label", 0, big));
      if (i > 0 && cc.labels[std::size_t(i)] <= cc.labels[std::size_t(i - 1)])
        fail("labels are not ascending");
    }
    word("loops");
    const int nl = integer("loop count", 0, big);
    word("candidates");
    const int nk = integer("candidate count", 0, big);
    done();
    for (int l = 0; l < nl; ++l) {
      next("loop");
      CellLoop loop;
      loop.label = integer("loop label", 0, K - 1);
      const int ns = integer("segment count", 1, big);
      for (int s = 0; s < ns; ++s) loop.segments.push_back(integer("segment", 0, big));
      done();
      cc.loops.push_back(std::move(loop));
    }
    for (int k = 0; k < nk; ++k) {
      next("candidate");
      CellCandidate cand;
      cand.rank = integer("rank", k, k);
      cand.score = real("score");
      cand.fallback = integer("fallback", 0, 1) != 0;
      word("offset");
      cand.offset.resize(K);
      for (int i = 0; i < K; ++i) cand.offset(i) = real("offset");
      done();
      cand.patches.resize(std::size_t(K));
      for (int i = 0; i < K; ++i) {
        next("label");
        integer("label index", i, i);
        const int np = integer("patch count", 0, big);
        std::string more;
        if (ls >> more) {
          if (more != "closed")
            fail("expected 'closed' or the end of the line, found '" + more + "'");
          const int ncl = integer("closed count", 1, 1 << 16);
          cand.closed_genera.resize(std::size_t(K));
          auto& cl = cand.closed_genera[std::size_t(i)];
          for (int q = 0; q < ncl; ++q) {
            cl.push_back(integer("closed genus", 0, big));
            if (q > 0 && cl.back() < cl[cl.size() - 2]) fail("closed genera are not ascending");
          }
        }
        done();
        for (int p = 0; p < np; ++p) {
          next("patch");
          CandidatePatch patch;
          patch.euler = integer("euler", -big, 2);
          const int n = integer("patch loop count", 1, big);
          for (int q = 0; q < n; ++q) {
            const int l = integer("patch loop", 0, nl - 1);
            if (cc.loops[std::size_t(l)].label != i)
              fail("loop " + std::to_string(l) + " is not a loop of label " + std::to_string(i));
            if (q > 0 && l <= patch.loops.back()) fail("patch loops are not ascending");
            patch.loops.push_back(l);
          }
          done();
          cand.patches[std::size_t(i)].push_back(std::move(patch));
        }
      }
      cc.candidates.push_back(std::move(cand));
    }
    out.push_back(std::move(cc));
  }
  next("end");
  done();
  return out;
}

/// Reads candidates from a file (see the stream version).
/// \throws loft::IoError if the file cannot be opened or is malformed (naming the line)
inline std::vector<CellCandidates> read_cell_candidates(const std::string& file) {
  std::ifstream f(file);
  if (!f) throw IoError(file, 0, "cannot open the file");
  return read_cell_candidates(f, file);
}

}  // namespace loft

#endif  // LOFT_SECTIONS_CANDIDATES_IO_HPP
