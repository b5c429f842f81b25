// Figure output conventions shared by every subcommand (mix/io/figure.hpp).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "mix/error.hpp"
#include "mix/io/figure.hpp"

using mix::io::figure_formats;

TEST_CASE("figure formats: svg, png and pdf, as a comma list", "[figure]") {
  CHECK(figure_formats("svg") == std::vector<std::string>{"svg"});
  CHECK(figure_formats("svg, png,pdf") == std::vector<std::string>{"svg", "png", "pdf"});
  CHECK_THROWS_WITH(figure_formats("bogus"), "--figure-format: 'bogus' is not svg, png or pdf");
  CHECK_THROWS_WITH(figure_formats("png,jpg"), "--figure-format: 'jpg' is not svg, png or pdf");
  CHECK_THROWS_WITH(figure_formats(""), "--figure-format: '' is not svg, png or pdf");
  CHECK_THROWS_WITH(figure_formats("svg,"), "--figure-format: '' is not svg, png or pdf");
  CHECK_THROWS_AS(figure_formats("SVG"), mix::InputError);
}

TEST_CASE("write_figure refuses an unknown format before writing anything", "[figure]") {
  mix::io::Figure fig;
  CHECK_THROWS_WITH(mix::io::write_figure(fig, "/nonexistent-dir-for-test/fig", {"gif"}),
                    "--figure-format: 'gif' is not svg, png or pdf");
}
