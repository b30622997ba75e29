// $NECKDYN directive comments -> Model::neck (docs/keywords.md, "neckdyn directives").
#include "directives.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "state.hpp"

namespace neckdyn::deck {

namespace {

struct Token {
  std::string text;
  int column = 0;  // 1-based
};

std::vector<Token> tokens_of(const std::string& line) {
  std::vector<Token> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    out.push_back(Token{line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return out;
}

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  return s;
}

bool parse_int(const std::string& s, int64_t& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e && b != e;
}

bool parse_real(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

// Most rows of kinematics.csv a deck may ask for (1e6: 1000 s at the default 1 ms, or 1 us steps
// over a 1 s test; a row is about 200 bytes).
constexpr double kMaxKinematicsRows = 1e6;

std::string at_text(const SourceLoc& l) { return fmt::format("{}:{}", l.file, l.line); }

class DirectiveReader {
 public:
  // Rigid bodies of *MAT_RIGID parts: parts merged by *CONSTRAINED_RIGID_BODIES form one body
  // (DeckState::rigid_groups, made by the resolver).
  explicit DirectiveReader(DeckState& s) : s_(s), m_(s.model), groups_(*s.rigid_groups) {}

  void read(const KeywordBlock& b) {
    const std::vector<Token> t = tokens_of(b.lines.empty() ? std::string(kDirectiveName) + " " + b.options
                                                           : b.lines[0].text);
    file_ = b.where.file;
    line_ = b.where.line;
    if (t.size() < 2) {
      error(1, kDirectiveName, "", "missing directive word (HEAD, T1, T1_ORIGIN, OCC_JOINT, KINEMATICS_DT, MUSCLE, SEGMENT or CORRIDORS)");
      return;
    }
    const std::string word = upper(t[1].text);
    const std::string kw = std::string(kDirectiveName) + " " + word;
    const SourceLoc loc{file_, line_};
    if (word == "HEAD" || word == "T1") {
      if (!arity(t, kw, 3, "<pid>")) return;
      Single& one = word == "HEAD" ? head_ : t1_;
      if (!first_time(one, t[1], kw, loc)) return;
      const int p = part_of(t[2], kw, "PID");
      if (p < 0) return;
      if (!is_rigid(p)) {
        error(t[2].column, kw, "PID",
              fmt::format("part {} is not a rigid body (the {} must be a *MAT_RIGID part)", m_.parts[p].id,
                          word == "HEAD" ? "head" : "T1"));
        return;
      }
      one.value = p;
      (word == "HEAD" ? m_.neck.head_loc : m_.neck.t1_loc) = loc;
    } else if (word == "T1_ORIGIN") {
      if (!arity(t, kw, 3, "<nid>")) return;
      if (!first_time(origin_, t[1], kw, loc)) return;
      int64_t id = 0;
      if (!parse_int(t[2].text, id)) {
        error(t[2].column, kw, "NID", fmt::format("'{}' is not an integer node id", t[2].text));
        return;
      }
      const auto it = m_.node_index.find(id);
      if (it == m_.node_index.end()) {
        error(t[2].column, kw, "NID", fmt::format("node {} is not defined", id));
        return;
      }
      origin_.value = it->second;
      origin_col_ = t[2].column;
    } else if (word == "OCC_JOINT") {
      if (!arity(t, kw, 3, "<eid>")) return;
      if (!first_time(occ_, t[1], kw, loc)) return;
      int64_t id = 0;
      if (!parse_int(t[2].text, id)) {
        error(t[2].column, kw, "EID", fmt::format("'{}' is not an integer element id", t[2].text));
        return;
      }
      for (size_t i = 0; i < m_.beams.size(); ++i)
        if (m_.beams[i].id == id) occ_.value = static_cast<int>(i);
      if (occ_.value < 0) {
        error(t[2].column, kw, "EID",
              fmt::format("*ELEMENT_BEAM {} is not defined (the C0-C1 joint must be a 6-DOF discrete beam)", id));
        return;
      }
      occ_col_ = t[2].column;
    } else if (word == "KINEMATICS_DT") {
      if (!arity(t, kw, 3, "<dt>")) return;
      if (!first_time(dt_, t[1], kw, loc)) return;
      double dt = 0;
      if (!parse_real(t[2].text, dt)) {
        error(t[2].column, kw, "DT", fmt::format("'{}' is not a number", t[2].text));
        return;
      }
      if (!(dt > 0.0)) {
        error(t[2].column, kw, "DT", fmt::format("{} is out of range (expected DT > 0)", t[2].text));
        return;
      }
      dt_.value = 0;
      dt_col_ = t[2].column;
      dt_text_ = t[2].text;
      m_.neck.kinematics_dt = dt;
    } else if (word == "MUSCLE") {
      if (!arity(t, kw, 5, "<pid> <name> <side>")) return;
      const int p = part_of(t[2], kw, "PID");
      bool ok = p >= 0;
      if (ok && (m_.parts[p].section < 0 || is_rigid(p))) {
        error(t[2].column, kw, "PID",
              fmt::format("part {} is not a deformable solid part (a muscle is made of *ELEMENT_SOLID parts)",
                          m_.parts[p].id));
        ok = false;
      }
      const std::string side = upper(t[4].text);
      if (side != "L" && side != "R") {
        error(t[4].column, kw, "SIDE", fmt::format("'{}' is not a side (expected L or R)", t[4].text));
        ok = false;
      }
      if (!ok) return;
      if (const auto it = muscle_of_part_.find(p); it != muscle_of_part_.end()) {
        error(t[2].column, kw, "PID",
              fmt::format("part {} is already in a muscle (at {})", m_.parts[p].id, at_text(it->second)));
        return;
      }
      muscle_of_part_[p] = loc;
      m_.neck.muscles.push_back(NeckMuscle{p, t[3].text, side[0], loc});
    } else if (word == "SEGMENT") {
      if (!arity(t, kw, 5, "<name> <lower pid> <upper pid>")) return;
      const int lo = part_of(t[3], kw, "LOWER");
      const int up = part_of(t[4], kw, "UPPER");
      bool ok = lo >= 0 && up >= 0;
      for (const auto& [p, tok, field] : {std::tuple{lo, &t[3], "LOWER"}, std::tuple{up, &t[4], "UPPER"}})
        if (p >= 0 && !is_rigid(p)) {
          error(tok->column, kw, field, fmt::format("part {} is not a *MAT_RIGID part (a segment is two bones)",
                                                    m_.parts[p].id));
          ok = false;
        }
      if (ok && root(lo) == root(up)) {
        error(t[4].column, kw, "UPPER",
              fmt::format("part {} is the same rigid body as part {}", m_.parts[up].id, m_.parts[lo].id));
        ok = false;
      }
      for (const NeckSegment& other : m_.neck.segments)
        if (ok && other.name == t[2].text) {
          error(t[2].column, kw, "NAME", fmt::format("segment '{}' is given twice (first at {})", t[2].text,
                                                     at_text(other.loc)));
          ok = false;
        }
      if (!ok) return;
      if (!segment_.given) segment_ = Single{true, 0, loc, t[1].column};
      m_.neck.segments.push_back(NeckSegment{t[2].text, lo, up, loc});
    } else if (word == "CORRIDORS") {
      if (!arity(t, kw, 3, "<file>")) return;
      if (!first_time(corridors_, t[1], kw, loc)) return;
      // Relative to the folder of the file that holds the directive, as *INCLUDE paths are.
      namespace fs = std::filesystem;
      fs::path path(t[2].text);
      if (path.is_relative()) path = fs::path(file_).parent_path() / path;
      path = path.lexically_normal();
      if (!fs::is_regular_file(path)) {
        error(t[2].column, kw, "FILE", fmt::format("corridor file '{}' does not exist", path.string()));
        return;
      }
      corridors_.value = 0;
      m_.neck.corridors = path.string();
    } else {
      error(t[1].column, kDirectiveName, "",
            fmt::format("unknown directive '{}' (known: HEAD, T1, T1_ORIGIN, OCC_JOINT, KINEMATICS_DT, MUSCLE, SEGMENT, CORRIDORS)",
                        t[1].text));
    }
  }

  // Whole-set checks once every directive is read.
  void finish() {
    NeckInfo& n = m_.neck;
    n.head_part = head_.value;
    n.t1_part = t1_.value;
    auto needs = [&](const Single& d, const std::string& word, const Single& other, const std::string& other_word) {
      if (d.given && !other.given)
        at(d.loc, d.column, std::string(kDirectiveName) + " " + word, "",
           fmt::format("needs {} {} too (the head kinematics are written relative to T1)", kDirectiveName, other_word));
    };
    needs(head_, "HEAD", t1_, "T1");
    needs(t1_, "T1", head_, "HEAD");
    if (head_.value >= 0 && t1_.value >= 0 && root(head_.value) == root(t1_.value))
      at(t1_.loc, t1_.column, std::string(kDirectiveName) + " T1", "PID",
         fmt::format("part {} is the same rigid body as the head (part {})", m_.parts[t1_.value].id,
                     m_.parts[head_.value].id));
    if (origin_.given && !t1_.given)
      at(origin_.loc, origin_.column, std::string(kDirectiveName) + " T1_ORIGIN", "",
         fmt::format("needs {} T1 (the origin is a node of the T1 body)", kDirectiveName));
    if (origin_.value >= 0 && t1_.value >= 0) {
      if (on_body(origin_.value, t1_.value)) n.t1_origin_node = origin_.value;
      else
        at(origin_.loc, origin_col_, std::string(kDirectiveName) + " T1_ORIGIN", "NID",
           fmt::format("node {} is not a node of the T1 body (part {})", m_.node_ids[origin_.value],
                       m_.parts[t1_.value].id));
    }
    if (occ_.given && !head_.given)
      at(occ_.loc, occ_.column, std::string(kDirectiveName) + " OCC_JOINT", "",
         fmt::format("needs {} HEAD (the joint loads are given on the head)", kDirectiveName));
    if (occ_.value >= 0 && head_.value >= 0) {
      const BeamElement& e = m_.beams[occ_.value];
      const PendingBeam& ref = s_.beams[occ_.value];  // the node ids as written on the beam
      if (e.n1 < 0 || e.n2 < 0)
        at(occ_.loc, occ_col_, std::string(kDirectiveName) + " OCC_JOINT", "EID",
           fmt::format("*ELEMENT_BEAM {} cannot be the C0-C1 joint: its node {} is not defined", e.id,
                       e.n1 < 0 ? ref.n1.id : ref.n2.id));
      else if (on_body(e.n1, head_.value) || on_body(e.n2, head_.value)) n.occ_joint = occ_.value;
      else
        at(occ_.loc, occ_col_, std::string(kDirectiveName) + " OCC_JOINT", "EID",
           fmt::format("*ELEMENT_BEAM {} does not act on the head: neither node {} nor node {} is on the head body "
                       "(part {})", e.id, m_.node_ids[e.n1], m_.node_ids[e.n2], m_.parts[head_.value].id));
    }
    if (segment_.given && !(head_.given && t1_.given))
      at(segment_.loc, segment_.column, std::string(kDirectiveName) + " SEGMENT", "",
         fmt::format("needs {} HEAD and {} T1 (segments.csv has the rows of kinematics.csv)", kDirectiveName,
                     kDirectiveName));
    if (dt_.given && !(head_.given && t1_.given))
      at(dt_.loc, dt_.column, std::string(kDirectiveName) + " KINEMATICS_DT", "",
         fmt::format("needs {} HEAD and {} T1 (it is the interval of kinematics.csv)", kDirectiveName, kDirectiveName));
    // kinematics.csv gets one row per DT up to ENDTIM, and all rows that fall in one time step
    // are made in that step: an interval that gives more rows than kMaxKinematicsRows is a typo.
    const double endtim = m_.termination.endtim;
    if (dt_.value >= 0 && std::isfinite(endtim) && endtim > 0 &&
        !(endtim / n.kinematics_dt <= kMaxKinematicsRows))
      at(dt_.loc, dt_col_, std::string(kDirectiveName) + " KINEMATICS_DT", "DT",
         fmt::format("{} gives {:.3g} rows of kinematics.csv up to ENDTIM = {:g} (at most {:.0e}: expected DT >= {:g})",
                     dt_text_, endtim / n.kinematics_dt, endtim, kMaxKinematicsRows,
                     endtim / kMaxKinematicsRows));
  }

 private:
  struct Single {
    bool given = false;
    int value = -1;
    SourceLoc loc;
    int column = 0;
  };

  int root(int p) const { return groups_.root(p); }

  bool is_rigid(int p) const { return RigidGroups::is_rigid_part(m_, p); }

  // Node `n` belongs to the rigid body of part `p`: a node of an element of one of its parts, or
  // one of their *CONSTRAINED_EXTRA_NODES.
  bool on_body(int32_t n, int p) {
    if (n < 0) return false;
    const int r = root(p);
    for (const SolidElement& el : m_.solids)
      if (el.part >= 0 && root(el.part) == r)
        for (int32_t k : el.nodes)
          if (k == n) return true;
    for (const ExtraNodes& x : m_.extra_nodes)
      if (x.part >= 0 && root(x.part) == r && std::find(x.nodes.begin(), x.nodes.end(), n) != x.nodes.end())
        return true;
    return false;
  }

  bool arity(const std::vector<Token>& t, const std::string& kw, size_t n, const std::string& usage) {
    if (t.size() < n) {
      error(t.back().column, kw, "",
            fmt::format("missing value (usage: {} {})", kw, usage));
      return false;
    }
    if (t.size() > n) {
      error(t[n].column, kw, "", fmt::format("unexpected '{}' (usage: {} {})", t[n].text, kw, usage));
      return false;
    }
    return true;
  }

  bool first_time(Single& d, const Token& word, const std::string& kw, const SourceLoc& loc) {
    if (d.given) {
      error(word.column, kw, "", fmt::format("given twice (first at {})", at_text(d.loc)));
      return false;
    }
    d.given = true;
    d.loc = loc;
    d.column = word.column;
    return true;
  }

  int part_of(const Token& tok, const std::string& kw, const std::string& field) {
    int64_t id = 0;
    if (!parse_int(tok.text, id)) {
      error(tok.column, kw, field, fmt::format("'{}' is not an integer part id", tok.text));
      return -1;
    }
    const int p = m_.find_part(id);
    if (p < 0) error(tok.column, kw, field, fmt::format("part {} is not defined", id));
    return p;
  }

  void error(int column, const std::string& kw, const std::string& field, const std::string& msg) {
    s_.diags.error(Where{file_, line_, column}, kw, field, msg);
  }
  void at(const SourceLoc& l, int column, const std::string& kw, const std::string& field, const std::string& msg) {
    s_.diags.error(Where{l.file, l.line, column}, kw, field, msg);
  }

  DeckState& s_;
  Model& m_;
  const RigidGroups& groups_;
  std::string file_;
  int line_ = 0;
  Single head_, t1_, origin_, occ_, dt_, segment_, corridors_;
  int origin_col_ = 0, occ_col_ = 0, dt_col_ = 0;
  std::string dt_text_;  // KINEMATICS_DT as written
  std::map<int, SourceLoc> muscle_of_part_;
};

}  // namespace

void read_directives(const std::vector<KeywordBlock>& blocks, DeckState& state) {
  DirectiveReader r(state);
  bool any = false;
  for (const KeywordBlock& b : blocks)
    if (is_directive(b)) {
      r.read(b);
      any = true;
    }
  if (any) r.finish();
}

}  // namespace neckdyn::deck
