// Report section: compaction (not yet written; the section is reported as failed).
#include "mix/error.hpp"
#include "section.hpp"

namespace mix::report::detail {

void compaction_section(SectionWriter&) {
  throw Error("this section is not generated yet", ExitCode::failure);
}

}  // namespace mix::report::detail
