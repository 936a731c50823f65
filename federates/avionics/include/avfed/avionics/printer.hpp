// The printout federate: an observer that prints an initialization listing and, at its own rate,
// the selected topics (config: topics = [globs], units = "si" | "us", layout = "memo" | "fields").
// layout "memo" (the default with units "us") prints the memo's quantities under the memo's names
// (XH YH ZH XDOTVH ZDOTH UH VH WH THEH PHIH PSIH PH QH RH, XDOTGSC ZGSC ZDOTGSC PSIHRC,
// DCC(1..4), the IMU's PI QI RI, AXI AYI AZI, THEI PHII PSII; docs/printout.md), XH and YH north
// and east of the start; topics of other types, and layout "fields", print every IDL field.
#pragma once
#include <sstream>
#include <string>
#include <vector>

#include "avfed/fedkit/core.hpp"
#include "avfed/mcap/cdr_idl.hpp"

namespace avfed::avionics {

class Printer : public fedkit::Core {
 public:
  explicit Printer(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  struct MemoValue {
    std::string name;
    std::size_t column = 0;  // index into the schema's flattened columns
    int scale = 0;           // a Scale of printer.cpp
  };
  struct Column {
    std::string topic, producer;
    fedkit::RawInput input;
    mcap::CdrSchema schema;
    std::vector<MemoValue> memo;  // empty: print every field
  };
  void PrintInitialization();
  void PrintFields(const Column& c, const std::vector<std::string>& values, std::ostringstream& o) const;
  void PrintMemo(const Column& c, const std::vector<std::string>& values, std::ostringstream& o);
  const fedkit::Scenario& scenario_;
  std::string name_;
  std::string units_;
  bool origin_set_ = false;
  double origin_lat_ = 0, origin_lon_ = 0;
  std::vector<Column> columns_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace avfed::avionics
