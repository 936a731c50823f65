// The printout federate: an observer that prints an initialization listing and, at its own rate,
// the fields of the selected topics (config: topics = [globs], units = "si" | "us").
#pragma once
#include <vector>

#include "avfed/fedkit/core.hpp"
#include "avfed/mcap/cdr_idl.hpp"

namespace avfed::avionics {

class Printer : public fedkit::Core {
 public:
  explicit Printer(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  struct Column {
    std::string topic, producer;
    fedkit::RawInput input;
    mcap::CdrSchema schema;
  };
  void PrintInitialization();
  const fedkit::Scenario& scenario_;
  std::string name_;
  std::string units_;
  std::vector<Column> columns_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace avfed::avionics
