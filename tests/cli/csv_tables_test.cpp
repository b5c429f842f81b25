// Multi-table CSV output (issue 21, conventions: "multi-table output as one file per table
// with -o DIR/ or a `table` column"): `--format csv -o DIR/` writes DIR/<table>.csv per
// table through mix::io::write_csv_tables, for every subcommand; `--csv-layout long` is
// one table with a leading `table` column where the tables share a header.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mixtool_csv_tables_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d.string();
}

std::string first_line(const std::string& path) {
  const std::string s = cli_slurp(path);
  return s.substr(0, s.find('\n'));
}

std::string second_line(const std::string& path) {
  const std::string s = cli_slurp(path);
  const auto a = s.find('\n');
  return a == std::string::npos ? "" : s.substr(a + 1, s.find('\n', a + 1) - a - 1);
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct Expected {
  std::string file, header;
};

// Runs `args --format csv -o DIR/` and checks: exit 0, exactly the expected files (no
// temporaries left), each file's header, the stderr note naming them in table order, and
// that the files are the tables of the one-file CSV output (same text, blank-line joined).
// Returns DIR.
std::string check_tables(const std::string& name, std::vector<std::string> args, const std::vector<Expected>& expected) {
  const std::string dir = fresh_dir(name);
  std::string shown;
  for (const auto& a : args) shown += " " + a;
  INFO("mixtool" << shown << " --format csv -o " << dir << "/");
  args.insert(args.end(), {"--format", "csv"});
  auto to_dir = args;
  to_dir.insert(to_dir.end(), {"-o", dir + "/"});
  const auto r = run_mixtool(to_dir);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.empty());
  std::vector<std::string> want, listed;
  for (const auto& e : expected) {
    want.push_back(e.file);
    listed.push_back(e.file);
  }
  std::sort(want.begin(), want.end());
  CHECK(files_in(dir) == want);
  std::string note = "mixtool: wrote " + std::to_string(expected.size()) + " table(s) to " + dir + "/: ";
  for (std::size_t i = 0; i < listed.size(); ++i) {
    if (i) note += ", ";
    note += listed[i];
  }
  CHECK(r.err.find(note + "\n") != std::string::npos);
  std::string joined;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const std::string path = dir + "/" + expected[i].file;
    CHECK(first_line(path) == expected[i].header);
    if (i) joined += '\n';
    joined += cli_slurp(path);
  }
  const auto one = run_mixtool(args);
  REQUIRE(one.code == 0);
  CHECK(joined == one.out);
  return dir;
}

const std::vector<std::string> blend_args{"blend", "datasets/stockpile_gradations.csv", "--target",
                                          "datasets/indiana_sp5_mix_design.csv", "--proportions", "11,12,39,38"};

}  // namespace

TEST_CASE("-o DIR/: blend, gradation, volumetrics write one CSV file per table", "[cli][csv]") {
  auto dir = check_tables("blend", blend_args,
                          {{"blend_proportions.csv", "Stockpile,\"optimised, %\",\"given, %\""},
                           {"blend_gradation.csv", "Sieve,\"Size, mm\",\"Target, %\",\"optimised, %\","
                                                   "\"optimised - target, %\",\"given, %\",\"given - target, %\""},
                           {"blend_summary.csv", "Quantity,optimised,given"}});
  CHECK(second_line(dir + "/blend_proportions.csv") == "half_inch_ca,0,11");  // --proportions 11,...
  fs::remove_all(dir);
  // sp5_gradations.csv: rep_sp5 passes 98.9 % and indiana_sp5 100 % of the 1/2" (12.5 mm) sieve; the
  // maximum density line and the 9.5 mm NMAS control points are 100 % there
  dir = check_tables("gradation", {"gradation", "datasets/sp5_gradations.csv"},
                     {{"gradation.csv", "Sieve,\"Size, mm\",\"rep_sp5, %\",\"indiana_sp5, %\","
                                        "\"Max density line (D = 12.5 mm), %\",\"Control min (9.5 mm NMAS), %\","
                                        "\"Control max, %\""},
                      {"gradation_properties.csv", "Property,rep_sp5,indiana_sp5"}});
  CHECK(second_line(dir + "/gradation.csv") == "\"1/2\"\"\",12.5,98.9,100,100,100,100");
  fs::remove_all(dir);
  dir = check_tables("volumetrics",
                     {"volumetrics", "datasets/volumetrics_rep_sp5.csv", "--p200", "2.5", "--nmas", "9.5", "--traffic",
                      "5"},
                     {{"volumetrics.csv", "Specimen ID,Rep SP5-1,Rep SP5-2,indiana_sp5_cat3"},
                      {"volumetrics_criteria.csv", "Specimen,Criterion,Value,Min,Max,Result"}});
  fs::remove_all(dir);
}

TEST_CASE("-o DIR/: compaction and mastercurve write one CSV file per table", "[cli][csv]") {
  auto dir = check_tables(
      "compaction",
      {"compaction", "datasets/compaction_loose_mixes.csv", "--specimen", "SP5-1,SP5-2", "--gmm", "2.431",
       "--gmb-final", "SP5-1=2.358,SP5-2=2.354", "--mass-g", "4800", "--ndes", "50", "--traffic-esals", "0.2",
       "--no-figure"},
      {{"compaction_points.csv", "Specimen,N,\"Height, mm\",Gmb,%Gmm"},
       {"compaction_criteria.csv", "Specimen,Check,N,%Gmm,Requirement,Result"},
       {"compaction_locking_point.csv", "Specimen,N,%Gmm,\"Resolution, mm\",Note"},
       {"compaction_indices.csv", "Specimen,N at 92 %,N at 98 %,CDI,CEI,TDI,Slope,Slope SE"},
       {"compaction_fits.csv", "Specimen,Model,Parameters (± SE),RMSE,R²,AIC,BIC,dAIC,Weight"},
       {"compaction_parameters.csv", "Specimen,Model,Parameter,Estimate,SE,CI low,CI high"},
       {"compaction_predictions.csv", "Specimen,Model,Target %Gmm,N,SE,CI low,CI high,Note"}});
  CHECK(second_line(dir + "/compaction_points.csv").rfind("SP5-1,1,", 0) == 0);
  fs::remove_all(dir);
  dir = check_tables("mastercurve", {"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--mix", "B34,RG3"},
                     {{"parameters.csv", "mix,parameter,unit,estimate,std_error,note"},
                      {"statistics.csv", "mix,points,parameters,Se,Sy,Se/Sy,R2,SSR"},
                      {"shift_factors.csv", "mix,temperature_C,points,log10_aT,std_error"}});
  fs::remove_all(dir);
}

TEST_CASE("-o DIR/: anova, tukey, pearson, factorial anova", "[cli][csv]") {
  // one tidy table each (its own `table` column), or the factorial's terms and simple effects
  auto dir = check_tables("anova", {"anova", "tests/data/bbr_m_value_raw.csv"},
                          {{"anova.csv", "table,response,temperature_C,group,n,mean,sd,source,ss,df,df2,ms,f,p_value,"
                                         "f_crit"}});
  fs::remove_all(dir);
  dir = check_tables("factorial",
                     {"anova", "tests/data/bbr_m_value_raw.csv", "--factors", "mix,temperature_C", "--simple-effects"},
                     {{"anova_terms.csv", "response,term,df,ss,ms,f,p_value"},
                      {"simple_effects.csv", "response,of,mix,temperature_C,a,b,diff,lwr,upr,p_adj,significant"}});
  fs::remove_all(dir);
  dir = check_tables("tukey", {"tukey", "tests/data/bbr_m_value_raw.csv"},
                     {{"tukey.csv", "table,response,temperature_C,method,a,b,diff,lwr,upr,p_adj,significant,group,n,"
                                    "mean,letters"}});
  fs::remove_all(dir);
  dir = check_tables("pearson", {"pearson", "datasets/mixtures.csv", "--columns", "gmm,vma_pct"},
                     {{"correlations.csv", "row,column,r,n,p,lower,upper"}});
  fs::remove_all(dir);
}

TEST_CASE("-o DIR/: dem predict, dem calibrate and design", "[cli][csv]") {
  auto dir = check_tables("dem_predict",
                          {"dem", "predict", "--gradation", "datasets/sp5_gradations.csv", "--blend", "rep_sp5", "--pb",
                           "5.7", "--gsb", "2.72", "--gb", "1.03", "--gmm", "2.504", "--particles", "60",
                           "--replicates", "1", "--gyrations", "3", "--threads", "1"},
                          {{"dem_curve.csv", "Gyration N,%Gmm mean,%Gmm SD,%Gmm min,%Gmm max,Height mm,Pressure kPa"}});
  fs::remove_all(dir);
  dir = check_tables("dem_calibrate",
                     {"dem", "calibrate", "--gradation", "datasets/indiana_sp5_mix_design.csv", "--pb", "6.0", "--gsb",
                      "2.692", "--gb", "1.03", "--gmm", "2.537", "--measured-model",
                      "datasets/compaction_model_params.csv", "--curve", "Cat3:N50", "--gyrations", "2", "--particles",
                      "60", "--shape", "sphere", "--replicates", "1", "--threads", "1", "--fit", "fam_scale",
                      "--initial-step", "0.3", "--max-evaluations", "2"},
                     {{"dem_calibration.csv", "Parameter,Value"},
                      {"dem_evaluations.csv", "Evaluation,fam_scale,friction,shape_ratio,RMSE %Gmm"},
                      {"dem_best_curve.csv", "Gyration N,%Gmm mean,Measured %Gmm"}});
  fs::remove_all(dir);
  // design_test.cpp's tiny design
  dir = check_tables("design",
                     {"design", "examples/design/stockpiles.csv", "--nmas", "12.5", "--gb", "1.03", "--pb", "4,8",
                      "--gse", "2.85", "--candidates", "3", "--particles", "30", "--shape", "sphere", "--ninitial", "1",
                      "--ndesign", "2", "--nmax", "3", "--target-va", "20", "--jobs", "1"},
                     {{"design_ranking.csv", "Rank,Candidate,Origin,Side of MDL,Pb %,Pb SE %,Gmm,VMA %,VFA %,Pbe %,DP,"
                                             "%Gmm Nini,%Gmm Nmax,Criteria,Tied with"},
                      {"design_candidates.csv", "Candidate,Origin,half_inch_ca %,half_inch_taconite %,rock_fines %,"
                                                "natural_sand %,Gsb,Mean P - P_MDL %,CA,FAc,FAf,P0.075 %"},
                      {"design_levels.csv", "Candidate,Pb %,Gmm,%Gmm Nini,%Gmm Ndes,%Gmm Nmax,Va %,Va SD %,VMA %"},
                      {"design_criteria.csv", "Candidate,Criterion,Value,Min,Max,Pass"}});
  fs::remove_all(dir);
}

TEST_CASE("-o DIR/: an existing directory without '/', nested directories created, files replaced whole",
          "[cli][csv]") {
  const std::string dir = fresh_dir("existing");
  fs::create_directories(dir);
  std::ofstream(dir + "/blend_summary.csv") << "old\n";
  std::ofstream(dir + "/notes.txt") << "kept\n";
  auto args = blend_args;
  args.insert(args.end(), {"--format", "csv", "-o", dir});
  auto r = run_mixtool(args);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(first_line(dir + "/blend_summary.csv") == "Quantity,optimised,given");
  CHECK(cli_slurp(dir + "/notes.txt") == "kept\n");  // other files are left alone
  CHECK(files_in(dir) == std::vector<std::string>{"blend_gradation.csv", "blend_proportions.csv", "blend_summary.csv",
                                                  "notes.txt"});
  // a missing DIR is created, parents included
  args.back() = dir + "/a/b/";
  r = run_mixtool(args);
  REQUIRE(r.code == 0);
  CHECK(files_in(dir + "/a/b") ==
        std::vector<std::string>{"blend_gradation.csv", "blend_proportions.csv", "blend_summary.csv"});
  fs::remove_all(dir);
}

TEST_CASE("-o DIR/ errors: a file, an unwritable directory, a directory in the way, a format other than CSV",
          "[cli][csv]") {
  const std::string base = fresh_dir("errors");
  fs::create_directories(base);
  auto with_output = [&](const std::string& out, const std::string& format = "csv") {
    auto a = blend_args;
    a.insert(a.end(), {"--format", format, "-o", out});
    return a;
  };
  // DIR/ names a file
  const std::string file = base + "/file.csv";
  std::ofstream(file) << "mine\n";
  auto r = run_mixtool(with_output(file + "/"));
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: " + file +
                     "/: cannot write the CSV tables there (a file of that name exists, not a directory)\n");
  CHECK(cli_slurp(file) == "mine\n");
  // DIR cannot be created under a file
  r = run_mixtool(with_output(file + "/sub/"));
  CHECK(r.code == 4);
  CHECK(r.err.rfind("mixtool: error: " + file + "/sub/: cannot create the directory for the CSV tables (", 0) == 0);
  // an unwritable directory: the first file is named with the OS reason, nothing is left
  // behind (as root, the command runs as nobody so that the mode bites)
  const std::string ro = base + "/readonly";
  fs::create_directories(ro);
  ::chmod(ro.c_str(), 0555);
  r = run_mixtool(with_output(ro + "/"), "", [] {
    if (::geteuid() == 0 && ::setuid(65534) != 0) _exit(125);
  });
  if (r.code == 127 && ::geteuid() == 0) {
    // nobody cannot reach the build (a checkout under a 0700 directory, as mktemp -d makes)
    WARN("unwritable-directory check skipped: user nobody cannot run " MIXTOOL_PATH);
  } else {
    CHECK(r.code == 4);
    CHECK(r.err == "mixtool: error: " + ro + "/blend_proportions.csv: cannot write (Permission denied)\n");
  }
  CHECK(files_in(ro).empty());
  // one name blocked by a directory: no file is written (all or none), no temporary left
  const std::string blocked = base + "/blocked";
  fs::create_directories(blocked + "/blend_summary.csv");
  std::ofstream(blocked + "/blend_proportions.csv") << "old\n";
  r = run_mixtool(with_output(blocked + "/"));
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: " + blocked + "/blend_summary.csv: cannot write (Is a directory)\n");
  CHECK(cli_slurp(blocked + "/blend_proportions.csv") == "old\n");
  CHECK(files_in(blocked) == std::vector<std::string>{"blend_proportions.csv", "blend_summary.csv"});
  // other formats write one file: a directory is refused, before anything is written
  for (const std::string format : {"text", "json", "md", "tex"}) {
    r = run_mixtool(with_output(base + "/out/", format));
    CHECK(r.code == 2);
    CHECK(r.err == "mixtool: error: -o " + base + "/out/: a directory takes one CSV file per table (--format csv); "
                   "--format " + format + " writes one file, so give a file name\n");
    r = run_mixtool(with_output(base, format));  // an existing directory without '/'
    CHECK(r.code == 2);
  }
  CHECK_FALSE(fs::exists(base + "/out"));
  ::chmod(ro.c_str(), 0755);
  fs::remove_all(base);
}

TEST_CASE("--csv-layout long: one table with a leading table column, refused when headers differ", "[cli][csv]") {
  // pearson: one table, gaining the column
  auto r = run_mixtool({"pearson", "datasets/mixtures.csv", "--columns", "gmm,vma_pct", "--format", "csv",
                        "--csv-layout", "long"});
  REQUIRE(r.code == 0);
  CHECK(r.out.rfind("table,row,column,r,n,p,lower,upper\ncorrelations,gmm,gmm,1,9,0,,\n", 0) == 0);
  // anova's tidy CSV already has one: unchanged
  const auto tables = run_mixtool({"anova", "tests/data/bbr_m_value_raw.csv", "--format", "csv"});
  r = run_mixtool({"anova", "tests/data/bbr_m_value_raw.csv", "--format", "csv", "--csv-layout", "long"});
  REQUIRE(r.code == 0);
  CHECK(r.out == tables.out);
  // blend's three tables have different columns: refused, naming two of them
  auto a = blend_args;
  a.insert(a.end(), {"--format", "csv", "--csv-layout", "long"});
  r = run_mixtool(a);
  CHECK(r.code == 2);
  CHECK(r.out.empty());
  CHECK(r.err == "mixtool: error: --csv-layout long: the tables do not share one header: 'blend_proportions' has "
                 "columns 'Stockpile', 'optimised, %', 'given, %'; 'blend_gradation' has 'Sieve', 'Size, mm', "
                 "'Target, %', 'optimised, %', 'optimised - target, %', 'given, %', 'given - target, %'; write one "
                 "file per table with -o DIR/ instead\n");
  // not for other formats, not with a directory, and only tables|long
  r = run_mixtool({"pearson", "datasets/mixtures.csv", "--columns", "gmm,vma_pct", "--format", "json", "--csv-layout",
                   "long"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: --csv-layout long is for --format csv, not --format json\n");
  const std::string dir = fresh_dir("long");
  r = run_mixtool({"pearson", "datasets/mixtures.csv", "--columns", "gmm,vma_pct", "--format", "csv", "--csv-layout",
                   "long", "-o", dir + "/"});
  CHECK(r.code == 2);
  CHECK(r.err.find("--csv-layout long writes one table, so give a file name") != std::string::npos);
  CHECK_FALSE(fs::exists(dir));
  r = run_mixtool({"pearson", "datasets/mixtures.csv", "--columns", "gmm,vma_pct", "--format", "csv", "--csv-layout",
                   "wide"});
  CHECK(r.code == 2);
}
