// Report section: mix_design (not yet written; the section is reported as failed).
#include "mix/error.hpp"
#include "section.hpp"

namespace mix::report::detail {

void mix_design_section(SectionWriter&) {
  throw Error("this section is not generated yet", ExitCode::failure);
}

}  // namespace mix::report::detail
