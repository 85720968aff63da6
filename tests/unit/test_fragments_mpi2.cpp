// Fragment finder in the solver on two ranks (runs under mpiexec -n 2): the
// coarse beam's right end (x0 > 1.1 m: 4 columns of 4 x 6, 96 particles)
// cut off by a band of failed particles (1.025 < x0 < 1.1 m, three columns)
// and moving at 1 m/s is the one fragment, gathered from its rank to rank 0:
// fragments.csv lists it with its count, mass and centroid, and every rank's
// labels mark exactly its particles.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/output_dir.hpp"
#include "model/model.hpp"
#include "solver/solver.hpp"

TEST_CASE("Fragments are gathered over ranks; rows and labels are those of one rank", "[fragments][mpi]")
{
  int size, rank;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  REQUIRE(size == 2);
  char tmpl[] = "/tmp/rc_frag_mpi_XXXXXX";
  std::string dir;
  if (rank == 0) dir = mkdtemp(tmpl);
  {
    int len = (int)dir.size();
    MPI_Bcast(&len, 1, MPI_INT, 0, PETSC_COMM_WORLD);
    dir.resize(len);
    MPI_Bcast(&dir[0], len, MPI_CHAR, 0, PETSC_COMM_WORLD);
  }
  REQUIRE(PetscOptionsClear(nullptr) == 0);
  REQUIRE(PetscOptionsInsertString(nullptr, "-options_file tests/case/coarse_elastic.opts") == 0);
  REQUIRE(PetscOptionsSetValue(nullptr, "-output_dir", dir.c_str()) == 0);
  Model m;
  REQUIRE(CaseOptionsFromOptions(&m.opt) == 0);
  REQUIRE(ModelBuild(&m) == 0);
  Solver s;
  REQUIRE(SolverCreate(&m, &s) == 0);
  double mass_end = 0, mx_end[3] = {0, 0, 0};
  int n_end = 0;
  for (int p = 0; p < s.np; ++p) {
    const double x0 = s.x0[3 * p];
    if (x0 > 1.025 && x0 < 1.1) s.failed[p] = 1.0;
    if (x0 > 1.1) {
      s.v[3 * p] = 1.0, mass_end += s.mass[p], ++n_end;
      for (int d = 0; d < 3; ++d) mx_end[d] += s.mass[p] * s.x[3 * p + d];
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, &mass_end, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, mx_end, 3, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &n_end, 1, MPI_INT, MPI_SUM, PETSC_COMM_WORLD);
  REQUIRE(n_end == 4 * 4 * 6);
  if (rank == 0) CHECK(s.np == 576); // the end lies on rank 1
  REQUIRE(OutputDirCreate(dir.c_str(), nullptr) == 0);
  REQUIRE(HistoryOpen(&s.fragments.out, dir + "/fragments.csv", FragmentColumns(), -1) == 0);
  REQUIRE(FragmentRecorderRun(&s) == 0);
  REQUIRE(HistoryClose(&s.fragments.out, true) == 0);
  // labels: exactly the end's particles, fragment 1
  int wrong = 0;
  for (int p = 0; p < s.np; ++p) wrong += s.fragments.label[p] != (s.x0[3 * p] > 1.1 ? 1.0 : -1.0);
  MPI_Allreduce(MPI_IN_PLACE, &wrong, 1, MPI_INT, MPI_SUM, PETSC_COMM_WORLD);
  CHECK(wrong == 0);
  REQUIRE(s.fragments.ran_n.size() == 1);
  CHECK(s.fragments.ran_n[0] == 1);
  if (rank == 0) {
    std::ifstream f(dir + "/fragments.csv");
    std::string header, row, extra;
    REQUIRE(std::getline(f, header));
    CHECK(header == "time_s,fragment,count,mass_kg,cx_m,cy_m,cz_m,speed_mps,rel_speed_mps");
    REQUIRE(std::getline(f, row));
    CHECK(!std::getline(f, extra));
    std::vector<double> v;
    std::stringstream ss(row);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(std::stod(c));
    REQUIRE(v.size() == 9);
    CHECK(v[0] == 0.0);
    CHECK(v[1] == 1.0);
    CHECK(v[2] == 96.0);
    CHECK(v[3] == Approx(mass_end).epsilon(1e-12));
    for (int d = 0; d < 3; ++d) CHECK(v[4 + d] == Approx(mx_end[d] / mass_end).epsilon(1e-12).margin(1e-14));
    CHECK(v[4] == Approx(1.15).epsilon(2e-3)); // the four end columns (lighter where the bar ends cut their cells)
    CHECK(v[7] == Approx(1.0).epsilon(1e-12));
    CHECK(v[8] == Approx(1.0).epsilon(1e-12)); // the main body is at rest
  }
  REQUIRE(SolverDestroy(&s) == 0);
  REQUIRE(ModelDestroy(&m) == 0);
}
