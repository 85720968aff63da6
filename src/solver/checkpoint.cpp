// Checkpoint and restart: the whole state (particles, bodies, bond history,
// energies, recorder clocks) in one HDF5 file, written aside and renamed
// into place so that a killed run always leaves a complete checkpoint.
#include <petscviewerhdf5.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

#include "core/version.hpp"
#include "io/output_dir.hpp"
#include "solver/solver.hpp"

namespace
{
// Options outside the fingerprint: output, monitor and run length, diagnostics.
bool OutsideFingerprint(const std::string &n)
{
  static const char *const names[] = {"output_dir",     "restart",        "overwrite",     "final_time",   "max_steps",       "rc_monitor",
                                      "rc_monitor_interval", "history_interval", "field_interval", "checkpoint_interval", "energy_error_max",
                                      "case_name",      "midspan_window", "history_force", "build_only",    "options_left", "options_file",    "rc_traceback",
                                      "log_view",       "help",           "cuda_timing",   "cuda_debug",   "cuda_device"};
  for (const char *x : names)
    if (n == x) return true;
  for (const char *p : {"section_", "region_", "fragment_", "log_", "malloc", "options_"})
    if (n.rfind(p, 0) == 0) return true;
  return false;
}

// Every option that changes the physics or the model (name -> value as given),
// and the commit, from the options database.
std::map<std::string, std::string> FingerprintNow()
{
  std::map<std::string, std::string> fp;
  char *all = nullptr;
  if (PetscOptionsGetAll(nullptr, &all)) return fp;
  const std::string text = all;
  PetscFree(all);
  auto is_name = [&](size_t i) { return text[i] == '-' && i + 1 < text.size() && (std::isalpha((unsigned char)text[i + 1]) || text[i + 1] == '_'); };
  size_t i = 0;
  std::string name;
  while (i < text.size()) {
    while (i < text.size() && text[i] == ' ') ++i;
    if (i >= text.size()) break;
    size_t e = text.find(' ', i);
    if (e == std::string::npos) e = text.size();
    if (is_name(i)) {
      name = text.substr(i + 1, e - i - 1);
      if (!OutsideFingerprint(name)) fp[name] = "";
    } else if (!name.empty() && fp.count(name)) fp[name] += (fp[name].empty() ? "" : " ") + text.substr(i, e - i);
    i = e;
  }
  fp["(commit)"] = RcGitCommit();
  return fp;
}

std::string FingerprintText(const std::map<std::string, std::string> &fp)
{
  std::string t;
  for (const auto &kv : fp) t += kv.first + "=" + kv.second + "\n";
  return t;
}

std::map<std::string, std::string> FingerprintParse(const std::string &t)
{
  std::map<std::string, std::string> fp;
  size_t i = 0;
  while (i < t.size()) {
    size_t e = t.find('\n', i);
    if (e == std::string::npos) e = t.size();
    const std::string line = t.substr(i, e - i);
    const size_t eq = line.find('=');
    if (eq != std::string::npos) fp[line.substr(0, eq)] = line.substr(eq + 1);
    i = e + 1;
  }
  return fp;
}

// FNV-1a (64 bit) of n doubles' bytes, continuing from h.
uint64_t Fnv1a(const void *data, size_t bytes, uint64_t h = 1469598103934665603ull)
{
  const unsigned char *p = static_cast<const unsigned char *>(data);
  for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

// The checksum of a distributed array: every rank's local part, in rank order.
PetscErrorCode ArrayChecksum(Vec v, char hex[17])
{
  PetscInt n;
  const PetscScalar *va;
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(v, &n));
  PetscCall(VecGetArrayRead(v, &va));
  unsigned long long mine = Fnv1a(va, sizeof(PetscScalar) * (size_t)n);
  PetscCall(VecRestoreArrayRead(v, &va));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  std::vector<unsigned long long> all(size);
  PetscCallMPI(MPI_Allgather(&mine, 1, MPI_UNSIGNED_LONG_LONG, all.data(), 1, MPI_UNSIGNED_LONG_LONG, PETSC_COMM_WORLD));
  std::snprintf(hex, 17, "%016llx", (unsigned long long)Fnv1a(all.data(), sizeof(unsigned long long) * all.size()));
  PetscFunctionReturn(0);
}

// Writes or reads one array. Distributed arrays have their local part on each
// rank; replicated ones (bodies, interfaces) are stored once, from rank 0.
PetscErrorCode CkptArray(PetscViewer viewer, bool write, const char name[], std::vector<double> &a, bool replicated)
{
  Vec v;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  const PetscInt nloc = (replicated && rank != 0) ? 0 : (PetscInt)a.size();
  PetscCall(VecCreate(PETSC_COMM_WORLD, &v));
  PetscCall(VecSetSizes(v, nloc, PETSC_DETERMINE));
  PetscCall(VecSetType(v, VECSTANDARD));
  PetscCall(PetscObjectSetName((PetscObject)v, name));
  if (write) {
    PetscScalar *va;
    PetscCall(VecGetArray(v, &va));
    for (PetscInt i = 0; i < nloc; ++i) va[i] = a[i];
    PetscCall(VecRestoreArray(v, &va));
    PetscCall(VecView(v, viewer));
    char hex[17];
    PetscCall(ArrayChecksum(v, hex));
    PetscCall(PetscViewerHDF5WriteObjectAttribute(viewer, (PetscObject)v, "checksum_fnv1a64", PETSC_STRING, hex));
  } else {
    PetscInt N;
    PetscBool has;
    char *group = nullptr;
    PetscCall(PetscViewerHDF5GetGroup(viewer, nullptr, &group));
    const std::string where = std::string(group ? group : "") + "/" + name;
    PetscCall(PetscFree(group));
    PetscCall(PetscViewerHDF5HasDataset(viewer, name, &has));
    PetscCheck(has, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "-restart: the checkpoint has no dataset %s (damaged, or of another case)",
               where.c_str());
    PetscCall(VecLoad(v, viewer));
    PetscCall(VecGetSize(v, &N));
    {
      // every dataset carries the checksum of what was written: a corrupted file is refused
      char hex[17], *stored = nullptr;
      PetscCall(PetscViewerHDF5HasObjectAttribute(viewer, (PetscObject)v, "checksum_fnv1a64", &has));
      PetscCheck(has, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "-restart: checkpoint dataset %s has no checksum (written by an older rcimpact)",
                 where.c_str());
      PetscCall(PetscViewerHDF5ReadObjectAttribute(viewer, (PetscObject)v, "checksum_fnv1a64", PETSC_STRING, nullptr, &stored));
      PetscCall(ArrayChecksum(v, hex));
      const bool same = std::strcmp(hex, stored) == 0;
      PetscCall(PetscFree(stored));
      PetscCheck(same, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED,
                 "-restart: checkpoint dataset %s fails its checksum (the file is corrupt): restart from another checkpoint or run from t = 0",
                 where.c_str());
    }
    const PetscScalar *va;
    PetscCall(VecGetArrayRead(v, &va));
    for (PetscInt i = 0; i < nloc; ++i) a[i] = PetscRealPart(va[i]);
    PetscCall(VecRestoreArrayRead(v, &va));
    if (replicated) PetscCallMPI(MPI_Bcast(a.data(), (int)a.size(), MPI_DOUBLE, 0, PETSC_COMM_WORLD));
  }
  PetscCall(VecDestroy(&v));
  PetscFunctionReturn(0);
}

// The section rows, the regional energies and the fragment finder's clock
// (rank 0's, replicated). The particle and cage work accumulators travel
// with the particle and body arrays.
PetscErrorCode CkptRecorders(Solver *s, PetscViewer viewer, bool write)
{
  PetscFunctionBeginUser;
  std::vector<double> sec, reg, frag;
  if (write) {
    SectionRecorderPack(s->sections, &sec);
    const RegionRecorder &r = s->regions;
    reg = {r.E[0], r.E[1], r.next, r.last_t, r.W_net[0], r.W_net[1]};
    const FragmentRecorder &f = s->fragments;
    frag = {(double)f.next_index, (double)f.ran_t.size()};
    frag.insert(frag.end(), f.ran_t.begin(), f.ran_t.end());
    frag.insert(frag.end(), f.ran_n.begin(), f.ran_n.end());
  }
  std::vector<double> header = {1.0, (double)sec.size(), (double)reg.size(), (double)frag.size()};
  PetscCall(PetscViewerHDF5PushGroup(viewer, "/recorders"));
  PetscCall(CkptArray(viewer, write, "header", header, true));
  if (!write) {
    PetscCheck(header[0] == 1.0, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "-restart: recorder state of another layout");
    sec.resize((size_t)header[1]), reg.resize((size_t)header[2]), frag.resize((size_t)header[3]);
  }
  PetscCall(CkptArray(viewer, write, "sections", sec, true));
  PetscCall(CkptArray(viewer, write, "regions", reg, true));
  PetscCall(CkptArray(viewer, write, "fragments", frag, true));
  PetscCall(PetscViewerHDF5PopGroup(viewer));
  if (!write) {
    PetscCall(SectionRecorderUnpack(&s->sections, sec));
    PetscCheck(reg.size() == 6 && frag.size() >= 2, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "-restart: recorder state not readable");
    RegionRecorder &r = s->regions;
    r.E[0] = reg[0], r.E[1] = reg[1], r.next = reg[2], r.last_t = reg[3], r.W_net[0] = reg[4], r.W_net[1] = reg[5];
    FragmentRecorder &f = s->fragments;
    const size_t nr = (size_t)frag[1];
    PetscCheck(frag.size() == 2 + 2 * nr, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "-restart: fragment recorder state not readable");
    f.next_index = (size_t)frag[0];
    f.ran_t.assign(frag.begin() + 2, frag.begin() + 2 + nr);
    f.ran_n.assign(frag.begin() + 2 + nr, frag.end());
  }
  PetscFunctionReturn(0);
}

PetscErrorCode CkptAll(Solver *s, PetscViewer viewer, bool write)
{
  PetscFunctionBeginUser;
  if (!write) {
    // the recorders' state (and the particles' work accumulators) came with them
    PetscBool has;
    PetscCall(PetscViewerHDF5HasGroup(viewer, "/recorders", &has));
    PetscCheck(has, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED,
               "-restart: the checkpoint has no recorder state (written by an older rcimpact): run the case from the start");
  }
  // Scalars: time, counters, energies, recorder clocks, field frames. The
  // energies and particle-steps are stored as sums over ranks; at a restart
  // rank 0 carries them (the shares of the others start from 0).
  Energies eg;
  PetscCall(SolverEnergiesGlobal(s, &eg));
  long long ps = s->particle_steps;
  PetscCall(ParSum(s->mpi, &ps, 1));
  long long np_global = s->np;
  PetscCall(ParSum(s->mpi, &np_global, 1));
  std::vector<double> sc = {s->t,
                            s->dt,
                            (double)s->step,
                            (double)ps,
                            eg.kinetic0,
                            eg.internal,
                            eg.hourglass,
                            eg.av,
                            eg.as,
                            eg.contact,
                            eg.bond,
                            eg.external,
                            s->next_history,
                            s->next_field,
                            s->next_monitor,
                            s->next_checkpoint,
                            (double)s->fields.times.size(),
                            (double)np_global,
                            s->dt_prev,
                            s->dt_stable};
  const size_t nfixed = sc.size();
  for (size_t f = 0; f < s->fields.times.size(); ++f) sc.push_back(s->fields.times[f]), sc.push_back((double)s->fields.counts[f]);
  std::vector<double> header(2);
  header[0] = (double)nfixed, header[1] = (double)sc.size();
  PetscCall(PetscViewerHDF5PushGroup(viewer, "/solver"));
  PetscCall(CkptArray(viewer, write, "header", header, true));
  if (!write) sc.resize((size_t)header[1]);
  PetscCall(CkptArray(viewer, write, "scalars", sc, true));
  std::vector<double> shares;
  {
    // This rank's shares of the energies and particle-steps (the sums above are
    // for reading; the shares continue the run to the bit).
    Energies &e = s->e;
    std::vector<double> sh = {e.internal, e.hourglass, e.av, e.as, e.contact, e.bond, e.external, (double)s->particle_steps};
    PetscCall(CkptArray(viewer, write, "shares", sh, false));
    shares = sh;
  }
  PetscCall(PetscViewerHDF5PopGroup(viewer));
  if (!write) {
    PetscCheck((size_t)header[0] == nfixed, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "-restart: checkpoint layout differs");
    PetscCheck((long long)sc[17] == np_global, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED,
               "-restart: the checkpoint holds %lld particles, the case builds %lld (same case needed)", (long long)sc[17], np_global);
    s->t = sc[0], s->dt = sc[1], s->step = (long long)sc[2], s->particle_steps = (long long)sc[3];
    s->e.kinetic0 = sc[4], s->e.internal = sc[5], s->e.hourglass = sc[6], s->e.av = sc[7], s->e.as = sc[8];
    s->e.contact = sc[9], s->e.bond = sc[10], s->e.external = sc[11];
    Energies &e = s->e; // then this rank's shares
    e.internal = shares[0], e.hourglass = shares[1], e.av = shares[2], e.as = shares[3], e.contact = shares[4], e.bond = shares[5];
    e.external = shares[6], s->particle_steps = (long long)shares[7];

    s->next_history = sc[12], s->next_field = sc[13], s->next_monitor = sc[14], s->next_checkpoint = sc[15];
    s->dt_prev = sc[18], s->dt_stable = sc[19];
    const int nframes = (int)sc[16];
    s->fields.times.clear(), s->fields.counts.clear();
    for (int f = 0; f < nframes; ++f)
      s->fields.times.push_back(sc[nfixed + 2 * f]), s->fields.counts.push_back((long long)sc[nfixed + 2 * f + 1]);
  }
  // Particles: this rank's owned set (after migrations not the set the case
  // builds), with its state and identity; counts per rank first.
  PetscCall(PetscViewerHDF5PushGroup(viewer, "/particles"));
  {
    const int nranks = s->mpi.size;
    std::vector<double> counts(nranks, 0.0);
    double mine = s->np;
    PetscCallMPI(MPI_Allgather(&mine, 1, MPI_DOUBLE, counts.data(), 1, MPI_DOUBLE, PETSC_COMM_WORLD));
    PetscCall(CkptArray(viewer, write, "counts", counts, true));
    if (!write) {
      double total = 0;
      for (double c : counts) total += c;
      PetscCheck((long long)total == np_global, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED,
                 "-restart: the checkpoint was written by another number of ranks (restart with the same mpiexec -n)");
      s->np = (int)counts[s->mpi.rank];
      SolverResizeParticles(s, 0);
    }
    for (const SolverParticleArray &pa : SolverParticleArrays(s)) {
      if (!pa.state) continue;
      std::vector<double> own(pa.a->begin(), pa.a->begin() + (size_t)s->np * pa.bs);
      PetscCall(CkptArray(viewer, write, pa.name, own, false));
      if (!write) std::copy(own.begin(), own.end(), pa.a->begin());
    }
    if (!write) PetscCall(SolverParticlesChanged(s));
  }
  PetscCall(PetscViewerHDF5PopGroup(viewer));
  for (BodyState &b : s->bodies) {
    PetscCall(PetscViewerHDF5PushGroup(viewer, ("/" + b.body->name).c_str()));
    std::vector<double> *barr[] = {&b.x, &b.v, &b.stress, &b.eps_p, &b.hg};
    const char *bname[] = {"x", "v", "stress", "eps_p", "hg"};
    for (int k = 0; k < 5; ++k) PetscCall(CkptArray(viewer, write, bname[k], *barr[k], true));
    if (!b.work.empty()) PetscCall(CkptArray(viewer, write, "work", b.work, true)); // the cage while the regional energy recorder runs
    if (!b.work_total.empty()) PetscCall(CkptArray(viewer, write, "work_total", b.work_total, true));
    PetscCall(PetscViewerHDF5PopGroup(viewer));
  }
  {
    // The interface impulses behind the history's interval-mean forces, and
    // the time of the last row (global values, the same on every rank).
    std::vector<double> imp = {s->last_history_t};
    for (const BodyState &b : s->bodies) imp.insert(imp.end(), b.impulse, b.impulse + 3), imp.insert(imp.end(), b.impulse_row, b.impulse_row + 3);
    PetscCall(PetscViewerHDF5PushGroup(viewer, "/recorders"));
    PetscCall(CkptArray(viewer, write, "impulse", imp, true));
    PetscCall(PetscViewerHDF5PopGroup(viewer));
    if (!write) {
      s->last_history_t = imp[0];
      size_t k = 1;
      for (BodyState &b : s->bodies) {
        for (int d = 0; d < 3; ++d) b.impulse[d] = imp[k++];
        for (int d = 0; d < 3; ++d) b.impulse_row[d] = imp[k++];
      }
    }
  }
  if (s->has_bond) {
    std::vector<double> bh(BOND_HIST_SIZE * s->bond.hist.size());
    if (write)
      for (size_t a = 0; a < s->bond.hist.size(); ++a) {
        const BondHist &h = s->bond.hist[a];
        const double v[BOND_HIST_SIZE] = {h.s, h.s_max_pos, h.s_max_neg, h.tau, h.work, h.uc[0], h.uc[1], h.uc[2]};
        for (int k = 0; k < BOND_HIST_SIZE; ++k) bh[BOND_HIST_SIZE * a + k] = v[k];
      }
    PetscCall(PetscViewerHDF5PushGroup(viewer, "/bond"));
    PetscCall(CkptArray(viewer, write, "hist", bh, true));
    PetscCall(PetscViewerHDF5PopGroup(viewer));
    if (!write)
      for (size_t a = 0; a < s->bond.hist.size(); ++a) {
        BondHist &h = s->bond.hist[a];
        const double *v = &bh[BOND_HIST_SIZE * a];
        h.s = v[0], h.s_max_pos = v[1], h.s_max_neg = v[2], h.tau = v[3], h.work = v[4];
        for (int d = 0; d < 3; ++d) h.uc[d] = v[5 + d];
      }
  }
  PetscCall(CkptRecorders(s, viewer, write));
  {
    // the times of the earlier restarts of this run (a checkpoint of an older rcimpact has none)
    PetscBool has = PETSC_TRUE;
    if (!write) PetscCall(PetscViewerHDF5HasGroup(viewer, "/restarts", &has));
    if (has) {
      std::vector<double> rt = s->restart_times, n = {(double)rt.size()};
      PetscCall(PetscViewerHDF5PushGroup(viewer, "/restarts"));
      PetscCall(CkptArray(viewer, write, "count", n, true));
      if (!write) rt.resize((size_t)n[0]);
      PetscCall(CkptArray(viewer, write, "times", rt, true));
      PetscCall(PetscViewerHDF5PopGroup(viewer));
      if (!write) s->restart_times = rt;
    }
  }
  if (write) {
    // what SolverCheckpointCheck compares at a restart
    const std::string fp = FingerprintText(FingerprintNow());
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "rcimpact_fingerprint", PETSC_STRING, fp.c_str()));
    PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "time_s", PETSC_REAL, &s->t));
  }
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode SolverCheckpointWrite(Solver *s)
{
  PetscViewer viewer;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(s->ev_output, 0, 0, 0, 0));
  const std::string path = std::string(s->model->opt.output_dir) + "/checkpoint.h5";
  PetscCall(HistoryFlush(&s->history));
  PetscCall(HistoryFlush(&s->regions.out));
  PetscCall(HistoryFlush(&s->fragments.out));
  if (s->sections.on) PetscCall(SectionRecorderWrite(s, false)); // the rows so far, as sections.h5.part
  PetscCall(SolverSyncBodyElements(s)); // MPI: element states from the ranks that step them
  {
    // A failed write (a full disk) removes the .tmp and keeps the last complete checkpoint.
    const std::string tmp = path + ".tmp";
    viewer = nullptr;
    errno = 0;
    PetscErrorCode ierr = PetscViewerHDF5Open(PETSC_COMM_WORLD, tmp.c_str(), FILE_MODE_WRITE, &viewer);
    if (!ierr) ierr = CkptAll(s, viewer, true);
    int err = ierr ? (errno ? errno : EIO) : 0;
    if (viewer) {
      errno = 0;
      if (PetscViewerDestroy(&viewer) && !err) err = errno ? errno : EIO;
    }
    PetscCall(ParMax(s->mpi, &err, 1));
    if (err && s->mpi.rank == 0) std::remove(tmp.c_str());
    PetscCheck(!err, PETSC_COMM_WORLD, PETSC_ERR_FILE_WRITE, "cannot write the checkpoint %s (%s)", tmp.c_str(), std::strerror(err));
  }
  PetscCall(RenameIntoPlace(path + ".tmp", path));
  PetscCall(PetscLogEventEnd(s->ev_output, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode SolverCheckpointCheck(Solver *s, const char file[])
{
  PetscViewer viewer;
  PetscBool exists, has;
  char *text = nullptr;
  double t = 0;
  PetscFunctionBeginUser;
  PetscCall(PetscTestFile(file, 'r', &exists));
  PetscCheck(exists, PETSC_COMM_WORLD, PETSC_ERR_FILE_OPEN, "-restart %s: checkpoint file does not exist", file);
  {
    // HDF5's own text is not the message: a truncated or overwritten file is named as such
    PetscBool hdf5 = H5Fis_hdf5(file) > 0 ? PETSC_TRUE : PETSC_FALSE;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &hdf5, 1, MPIU_BOOL, MPI_LAND, PETSC_COMM_WORLD));
    PetscCheck(hdf5, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "-restart %s: not a readable HDF5 checkpoint (truncated or corrupt)", file);
    const PetscErrorCode ierr = PetscViewerHDF5Open(PETSC_COMM_WORLD, file, FILE_MODE_READ, &viewer);
    PetscCheck(!ierr, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "-restart %s: not a readable HDF5 checkpoint (truncated or corrupt)", file);
  }
  PetscCall(PetscViewerHDF5HasAttribute(viewer, "/", "rcimpact_fingerprint", &has));
  if (has) {
    PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/", "rcimpact_fingerprint", PETSC_STRING, nullptr, &text));
    PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/", "time_s", PETSC_REAL, nullptr, &t));
  }
  PetscCall(PetscViewerDestroy(&viewer));
  PetscCheck(has, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED,
             "-restart %s: the checkpoint has no option fingerprint (written by an older rcimpact): run the case from the start", file);
  const std::map<std::string, std::string> then = FingerprintParse(text), now = FingerprintNow();
  PetscCall(PetscFree(text));
  std::string diff;
  int n = 0;
  auto shown = [](const std::map<std::string, std::string> &m, const std::string &k) {
    auto it = m.find(k);
    return it == m.end() ? std::string("not given") : it->second.empty() ? std::string("given") : it->second;
  };
  std::map<std::string, int> keys;
  for (const auto &kv : then) keys[kv.first] = 1;
  for (const auto &kv : now) keys[kv.first] = 1;
  for (const auto &kv : keys) {
    const std::string &k = kv.first;
    if (shown(then, k) == shown(now, k)) continue;
    const std::string name = k == "(commit)" ? std::string("the commit") : "-" + k;
    diff += (n++ ? "; " : "") + name + " " + shown(now, k) + " (checkpoint: " + shown(then, k) + ")";
  }
  PetscCheck(diff.empty(), PETSC_COMM_WORLD, PETSC_ERR_ARG_INCOMP,
             "-restart %s: written with other physics or model options: %s; restart with the checkpoint's options, or run from t = 0 with -overwrite",
             file, diff.c_str());
  PetscCheck(s->model->opt.final_time > t * (1 + 1e-12), PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-restart %s: -final_time %g s is not after the checkpoint's time %g s: nothing to run", file, s->model->opt.final_time, t);
  PetscFunctionReturn(0);
}

PetscErrorCode SolverCheckpointRead(Solver *s, const char file[])
{
  PetscViewer viewer;
  PetscBool exists;
  PetscFunctionBeginUser;
  PetscCall(PetscTestFile(file, 'r', &exists));
  PetscCheck(exists, PETSC_COMM_WORLD, PETSC_ERR_FILE_OPEN, "-restart %s: checkpoint file does not exist", file);
  PetscCall(PetscViewerHDF5Open(PETSC_COMM_WORLD, file, FILE_MODE_READ, &viewer));
  {
    const PetscErrorCode ierr = CkptAll(s, viewer, false);
    if (ierr && ierr != PETSC_ERR_FILE_UNEXPECTED) {
      // an HDF5 failure inside (a truncated file): named as such, not as HDF5's internals
      (void)PetscViewerDestroy(&viewer);
      SETERRQ(PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "-restart %s: cannot read the checkpoint (truncated or corrupt HDF5 file)", file);
    }
    PetscCall(ierr);
  }
  PetscCall(PetscViewerDestroy(&viewer));
  // this process's share of the run starts here
  s->restart_times.push_back(s->t);
  s->step0 = s->step;
  s->particle_steps0 = s->particle_steps;
  PetscFunctionReturn(0);
}
