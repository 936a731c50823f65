// Reading the one parameter file (models/helicopter/data/ch47b.toml): every entry is a table
// { value, unit, confidence, source }; a missing or malformed entry is an error naming its key.
#pragma once
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace avfed::models::helicopter {

class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A parsed parameter file plus the FNV-1a 64 hash of its bytes (recorded in the STABDER table).
class ParameterFile {
 public:
  static ParameterFile Load(const std::string& path);
  static ParameterFile Parse(std::string_view text, const std::string& name);
  ~ParameterFile();
  ParameterFile(ParameterFile&&) noexcept;
  ParameterFile& operator=(ParameterFile&&) noexcept;

  // "section.key" -> value; throws ParameterError naming the key and the file.
  double Number(std::string_view dotted_key) const;
  std::vector<double> Numbers(std::string_view dotted_key) const;
  bool Has(std::string_view dotted_key) const;
  bool Flag(std::string_view dotted_key) const;         // a TOML boolean
  std::string Text(std::string_view dotted_key) const;  // a TOML string
  std::uint64_t Hash() const { return hash_; }
  const std::string& Name() const { return name_; }

 private:
  ParameterFile() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t hash_ = 0;
  std::string name_;
};

std::string HashHex(std::uint64_t h);

}  // namespace avfed::models::helicopter
