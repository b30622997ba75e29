#include "cards.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "neckdyn/errors.hpp"

namespace neckdyn::deck {

std::string upper_case(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::toupper(c); });
  return out;
}

std::string number_text(double v) { return fmt::format("{}", v); }

// ---------------------------------------------------------------------------------------------
ParameterTable::ParameterTable(const std::vector<std::pair<std::string, std::string>>& overrides) {
  for (const auto& [name, value] : overrides) overrides_[upper_case(name)] = Override{name, value};
}

const Parameter* ParameterTable::find(std::string_view name) const {
  const auto it = index_.find(upper_case(name));
  return it == index_.end() ? nullptr : &params_[it->second];
}

std::optional<std::string> ParameterTable::take_override(std::string_view name) {
  const auto it = overrides_.find(upper_case(name));
  if (it == overrides_.end()) return std::nullopt;
  it->second.used = true;
  return it->second.value;
}

void ParameterTable::define(Parameter p) {
  const std::string key = upper_case(p.name);
  const auto it = index_.find(key);
  if (it != index_.end()) {
    params_[it->second] = std::move(p);
    return;
  }
  index_[key] = params_.size();
  params_.push_back(std::move(p));
}

std::vector<std::string> ParameterTable::unused_overrides() const {
  std::vector<std::string> out;
  for (const auto& [key, o] : overrides_)
    if (!o.used) out.push_back(o.name);
  return out;
}

// ---------------------------------------------------------------------------------------------
const FieldValue& Card::value(std::string_view field) const {
  size_t i = 0;
  while (i < spec_->size() && (*spec_)[i].name != field) ++i;
  NECKDYN_ASSERT(i < spec_->size(), fmt::format("card has no field {}", field));
  return values_[i];
}

// ---------------------------------------------------------------------------------------------
namespace {

bool only_text(const CardSpec& spec) {
  return spec.size() == 1 && spec[0].type == FieldType::Text;
}

bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

std::string expected_text(FieldType t) {
  return t == FieldType::Integer ? "expected an integer, e.g. 12"
                                 : "expected a real, e.g. 1.5, 1.0e-3, 1.0+4";
}

}  // namespace

CardReader::CardReader(const KeywordBlock& block, bool long_default, const ParameterTable& params,
                       Diagnostics& diags)
    : block_(block), long_(block.long_format.value_or(long_default)), params_(params), diags_(diags) {}

bool CardReader::skip_blank_lines() {
  while (pos_ < block_.lines.size() &&
         block_.lines[pos_].text.find_first_not_of(" \t") == std::string::npos)
    ++pos_;
  return pos_ < block_.lines.size();
}

bool CardReader::has_data() const {
  for (size_t i = pos_; i < block_.lines.size(); ++i)
    if (block_.lines[i].text.find_first_not_of(" \t") != std::string::npos) return true;
  return false;
}

void CardReader::expect_end() {
  for (; pos_ < block_.lines.size(); ++pos_) {
    const DataLine& l = block_.lines[pos_];
    if (l.text.find_first_not_of(" \t") != std::string::npos)
      error(Where{l.where.file, l.where.line, 1}, "",
            "unexpected data line (all cards of the keyword have been read)", "extra line");
  }
}

std::vector<RawField> CardReader::split(const DataLine& line, const CardSpec& spec, bool& ok) {
  if (!only_text(spec) && is_free_format(line.text)) {
    std::vector<RawField> fields = split_free(line.text);
    while (fields.size() > spec.size() && fields.back().text.empty()) fields.pop_back();
    if (fields.size() > spec.size()) {
      error(Where{line.where.file, line.where.line, fields[spec.size()].column}, "",
            fmt::format("{} fields on a free-format line; the card has {}", fields.size(), spec.size()),
            "too many fields");
      ok = false;
      fields.resize(spec.size());
    }
    fields.resize(spec.size());
    return fields;
  }
  const auto tab = line.text.find('\t');
  if (tab != std::string::npos && !only_text(spec)) {
    error(Where{line.where.file, line.where.line, static_cast<int>(tab) + 1}, "",
          "tab character in a fixed-column line (tabs are not expanded; use spaces or commas)",
          "tab");
    ok = false;
  }
  std::vector<int> widths;
  for (const FieldSpec& f : spec) widths.push_back(f.width_in(long_));
  return split_fixed(line.text, widths);
}

bool CardReader::substitute(RawField& f, const FieldSpec& spec, const Where& w) {
  const std::string& t = f.text;
  const bool negate = t.size() > 1 && t[0] == '-' && t[1] == '&';
  if (t.empty() || (t[0] != '&' && !negate)) return true;
  const std::string name = t.substr(negate ? 2 : 1);
  if (name.empty() || !std::all_of(name.begin(), name.end(), is_name_char)) {
    if (spec.type == FieldType::Text) return true;  // text that merely starts with '&'
    error(w, spec.name, fmt::format("'{}' is not a parameter reference (expected &NAME or -&NAME)", t),
          "bad reference");
    return false;
  }
  const Parameter* p = params_.find(name);
  if (!p) {
    error(w, spec.name, fmt::format("parameter &{} is not defined (define it with *PARAMETER before its use)", name),
          "undefined parameter");
    return false;
  }
  if (!negate) {
    f.text = p->type == 'C' ? p->value : number_text(p->number);
    return true;
  }
  if (p->type == 'C') {
    error(w, spec.name, fmt::format("-&{} negates a character parameter", name), "bad reference");
    return false;
  }
  f.text = number_text(-p->number);
  return true;
}

namespace {

// The integer part of a real, or the nearest int64 when it lies outside their range (the cast
// alone is undefined there, e.g. for 1e25).
int64_t saturated_integer(double r) {
  if (r >= 0x1p63) return std::numeric_limits<int64_t>::max();
  if (r < -0x1p63) return std::numeric_limits<int64_t>::min();
  return static_cast<int64_t>(r);
}

}  // namespace

bool CardReader::convert(const FieldSpec& spec, FieldValue& v, const std::string& shown) {
  if (spec.type == FieldType::Integer) {
    const auto i = parse_integer(v.text);
    if (!i) {
      const bool real = parse_real(v.text).has_value();
      error(v.where, spec.name,
            fmt::format("{} is not an integer ({})", shown,
                        real ? "expected a whole number; a real with a fraction is not accepted"
                             : expected_text(FieldType::Integer)),
            "not an integer");
      return false;
    }
    v.integer = *i;
    v.real = static_cast<double>(*i);
  } else {
    const auto r = parse_real(v.text);
    if (!r) {
      error(v.where, spec.name, fmt::format("{} is not a number ({})", shown, expected_text(FieldType::Real)),
            "not a number");
      return false;
    }
    v.real = *r;
    v.integer = saturated_integer(*r);
  }
  if (spec.range && !spec.range->contains(v.real)) {
    error(v.where, spec.name,
          fmt::format("{} is out of range (expected {})", v.text, spec.range->describe(spec.name)),
          "out of range");
    return false;
  }
  return true;
}

Card CardReader::next(const CardSpec& spec, bool required) {
  std::vector<FieldValue> values(spec.size());
  if (pos_ >= block_.lines.size()) {
    const Where at = block_.lines.empty() ? block_.where : block_.lines.back().where;
    for (size_t i = 0; i < spec.size(); ++i) {
      values[i].where = at;
      values[i].real = spec[i].default_value;
      values[i].integer = static_cast<int64_t>(spec[i].default_value);
    }
    if (required) {
      std::string names;
      for (const FieldSpec& f : spec) names += (names.empty() ? "" : " ") + f.name;
      error(block_.where, "", fmt::format("missing card ({})", names), "missing card");
    }
    return Card(spec, std::move(values), at, false, !required);
  }
  const DataLine& line = block_.lines[pos_++];
  bool ok = true;
  std::vector<RawField> raw = split(line, spec, ok);
  for (size_t i = 0; i < spec.size(); ++i) {
    FieldValue& v = values[i];
    v.where = Where{line.where.file, line.where.line, raw[i].column};
    const std::string written = raw[i].text;
    if (!substitute(raw[i], spec[i], v.where)) {
      ok = false;
      continue;
    }
    v.text = raw[i].text;
    v.blank = v.text.empty();
    v.real = spec[i].default_value;
    v.integer = static_cast<int64_t>(spec[i].default_value);
    if (v.blank) {
      if (spec[i].required) {
        error(v.where, spec[i].name, "missing value (the field is required)", "missing value");
        ok = false;
      }
      continue;
    }
    if (spec[i].type == FieldType::Text) continue;
    const std::string shown = written == v.text ? fmt::format("'{}'", v.text)
                                                : fmt::format("'{}' (from {})", v.text, written);
    if (!convert(spec[i], v, shown)) ok = false;
  }
  return Card(spec, std::move(values), Where{line.where.file, line.where.line, 1}, true, ok);
}

}  // namespace neckdyn::deck
