// Declaring, reading and checking parameters.
//
// Every entry is declared once with a default, a pattern, a unit and a doc
// string (`declare`). Values are read from a deal.II parameter file and then
// from `--set "Section/Sub/Name=value"` overrides (`ParameterSource::read`).
// Stages read values through `Parameters`, which knows where each value came
// from, so that a physically impossible value is reported with the entry, the
// value, the file and the line.
#pragma once

#include "common/error.h"

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace cocoa
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  /// Split "A/B/Name" into {"A","B"} and "Name".
  std::pair<std::vector<std::string>, std::string>
  split_path(const std::string &path);

  /// Declare the entry at @p path ("Section/Sub/Name"). The doc string shown
  /// by --print-parameters is "[unit] doc Values: <pattern>." (the pattern's
  /// bounds or choices; none for Patterns::Anything). Use unit "-" for
  /// dimensionless numbers and for non-numeric entries.
  void
  declare(ParameterHandler &              prm,
          const std::string &             path,
          const std::string &             default_value,
          const Patterns::PatternBase &   pattern,
          const std::string &             unit,
          const std::string &             doc);

  /// Where the values of a ParameterHandler came from: a file and a list of
  /// overrides, applied in order.
  class ParameterSource
  {
  public:
    /// Parse @p file (if not empty) and then the @p overrides into @p prm.
    /// Throws InputError naming the file, line, entry and value on an unknown
    /// entry or a value that does not match its pattern.
    void
    read(ParameterHandler &              prm,
         const std::string &             file,
         const std::vector<std::string> &overrides);

    const std::string &
    file() const
    {
      return file_;
    }
    const std::vector<std::string> &
    overrides() const
    {
      return overrides_;
    }

    /// "file 'x.prm', line 12", "--set override 'A/B=1'" or "default value".
    std::string
    origin(const std::string &path) const;

  private:
    std::string              file_;
    std::vector<std::string> overrides_;
  };

  /// Read access to parsed parameters by full path, with checks that report
  /// the entry, its value and its origin.
  class Parameters
  {
  public:
    Parameters(const ParameterHandler &prm, const ParameterSource &source)
      : prm(prm)
      , source(source)
    {}

    std::string
    get(const std::string &path) const;
    double
    get_double(const std::string &path) const;
    long
    get_integer(const std::string &path) const;
    bool
    get_bool(const std::string &path) const;
    /// The items of a comma-separated list, trimmed; empty items skipped.
    /// The one list parser: the numeric lists below are built on it.
    std::vector<std::string>
    get_list(const std::string &path) const;
    /// A comma-separated list of numbers.
    std::vector<double>
    get_doubles(const std::string &path) const;
    /// A comma-separated list of numbers, none negative (nor NaN).
    std::vector<double>
    non_negative_doubles(const std::string &path) const;

    /// Value > 0, else InputError saying why ("a mass must be positive").
    double
    positive(const std::string &path, const std::string &why = "") const;
    /// Value >= 0.
    double
    non_negative(const std::string &path, const std::string &why = "") const;
    /// lo < value < hi.
    double
    in_open_interval(const std::string &path,
                     double             lo,
                     double             hi,
                     const std::string &why = "") const;
    /// lo <= value <= hi.
    double
    in_closed_interval(const std::string &path,
                       double             lo,
                       double             hi,
                       const std::string &why = "") const;

    /// An InputError about the entry at @p path: "Entry 'A/B' = 'v' (file
    /// 'x.prm', line 3): <message>".
    [[nodiscard]] InputError
    error(const std::string &path, const std::string &message) const;

    const ParameterHandler &
    handler() const
    {
      return prm;
    }
    const ParameterSource &
    origin() const
    {
      return source;
    }

  private:
    const ParameterHandler &prm;
    const ParameterSource & source;
  };

  /// The parameter values in use, as a complete parameter file (every entry,
  /// without doc strings): what a run writes next to its results.
  std::string
  parameters_as_text(const ParameterHandler &prm);
} // namespace cocoa
