// Host driver of the CUDA backend (see cuda_backend.hpp): options, the
// device state's setup from the Solver, the step and its synchronisation
// points (failures become the host's PETSc errors, list rebuilds, the pause
// protocol), downloads for the recorders, run.json and the timing report.
// Device code lives in cuda_*.cu behind cuda_device.hpp.
#include "backend/cuda_backend.hpp"

#include <petsctime.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "io/json_writer.hpp"
#include "solver/solver.hpp"

PetscErrorCode CudaOptionsFromOptions(CudaOptions *o)
{
  PetscFunctionBeginUser;
  *o = CudaOptions();
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "CUDA backend (-backend cuda)", "rcimpact");
  PetscCall(PetscOptionsInt("-cuda_device", "CUDA device to run on (default: the rank within its host modulo the device count)", "", o->device,
                            &o->device, &o->device_set));
  PetscCall(PetscOptionsInt("-cuda_sync_interval", "Steps between checks of the device status and list rebuilds", "", o->sync_interval,
                            &o->sync_interval, nullptr));
  PetscCall(PetscOptionsBool("-cuda_graph", "Launch each step as one CUDA graph", "", o->graph, &o->graph, nullptr));
  PetscCall(PetscOptionsBool("-cuda_timing", "Time each phase with CUDA events (no graph, a synchronisation per step)", "", o->timing,
                             &o->timing, nullptr));
  PetscCall(PetscOptionsBool("-cuda_debug", "Synchronise and check after every kernel", "", o->debug, &o->debug, nullptr));
  PetscOptionsEnd();
  PetscCheck(o->sync_interval >= 1, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-cuda_sync_interval %" PetscInt_FMT ": expected >= 1",
             o->sync_interval);
  PetscFunctionReturn(0);
}

#if defined(RC_HAVE_CUDA)

#include "backend/cuda_device.hpp"

namespace
{
struct CudaBackend {
  CudaDev *dev = nullptr;
  CudaSetup setup;
  PetscInt sync_interval = 10;
  PetscInt device = 0;
  PetscBool graph = PETSC_TRUE, timing = PETSC_FALSE, debug = PETSC_FALSE;
  int since_sync = 0;
  double dt_uploaded = -1.0;
  CudaScalars sc{};
  bool sc_valid = false;
  // bookkeeping for the report
  long long n_rebuilds = 0, n_pauses = 0, n_syncs = 0;
  double t_rebuild = 0.0, t_contact_host = 0.0; // wall s
  std::vector<double> phase_ms;
  std::vector<const char *> phase_names;
  long long timed_steps = 0;
  // the step loop as the device ran it: from the end of the setup to the last sync
  double t_loop0 = 0.0, t_loop1 = 0.0;
  long long step0 = 0, step1 = 0;
  long long built_at_step = -1; // the lists were last built before this step
  // A rebuild found due at a sync waits for the next step, so that the
  // scratch of the last step (which the build reuses) stays readable.
  bool rebuild_pending = false, pause_pending = false;
  // several MPI ranks (halo.hpp): the step in two parts around the exchanges
  bool mpi = false;
  std::vector<double> mid; // mid-step partial sums (contact node forces, bond motion), summed over ranks
};

CudaBackend *Get(const Solver *s) { return static_cast<CudaBackend *>(s->cuda); }

double Wall()
{
  PetscLogDouble t;
  PetscTime(&t);
  return t;
}

#define RC_DEVCALL(cb, call)                                                                                                           \
  do {                                                                                                                                 \
    if (call) SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "CUDA backend: %s", CudaDevError((cb)->dev));                                  \
  } while (0)

// Candidates of contact k from the host's search, with the node-side list.
void CandidatesFromHost(const ContactInterface &ci, int nn, CudaContactCandidates *c)
{
  c->particle = ci.cand_particle;
  c->face = ci.cand_face;
  c->start = ci.cand_start;
  if (c->start.empty()) c->start.assign(1, 0);
  const int ncand = (int)c->particle.size();
  c->node_start.assign(nn + 1, 0);
  for (int i = 0; i < ncand; ++i)
    for (int t = c->start[i]; t < c->start[i + 1]; ++t)
      for (int k = 0; k < 4; ++k) c->node_start[ci.surf.quad[4 * c->face[t] + k] + 1]++;
  for (int n = 0; n < nn; ++n) c->node_start[n + 1] += c->node_start[n];
  const int ne = c->node_start[nn];
  c->node_cand.resize(ne), c->node_face.resize(ne), c->node_corner.resize(ne);
  std::vector<int> fill(c->node_start.begin(), c->node_start.end() - 1);
  for (int i = 0; i < ncand; ++i)
    for (int t = c->start[i]; t < c->start[i + 1]; ++t)
      for (int k = 0; k < 4; ++k) {
        const int f = c->face[t], slot = fill[ci.surf.quad[4 * f + k]]++;
        c->node_cand[slot] = i, c->node_face[slot] = f, c->node_corner[slot] = k;
      }
}

// Neighbour lists on the device and contact candidates on the host, both at
// the current positions (they share their build positions).
PetscErrorCode Rebuild(Solver *s, bool download_positions)
{
  CudaBackend *cb = Get(s);
  PetscFunctionBeginUser;
  const double t0 = Wall();
  RC_DEVCALL(cb, CudaDevBuildNeighbors(cb->dev));
  if (!s->contacts.empty()) {
    if (download_positions) RC_DEVCALL(cb, CudaDevDownload(cb->dev, CUDA_DL_X | CUDA_DL_BODIES));
    const double t1 = Wall();
    for (size_t k = 0; k < s->contacts.size(); ++k) {
      BodyState &b = s->bodies[s->contact_body[k]];
      PetscCall(ContactCandidatesBuild(&s->contacts[k], s->P, b.fb));
      CudaContactCandidates c;
      CandidatesFromHost(s->contacts[k], b.fb.nn, &c);
      RC_DEVCALL(cb, CudaDevSetContactCandidates(cb->dev, (int)k, c));
    }
    cb->t_contact_host += Wall() - t1;
  }
  RC_DEVCALL(cb, CudaDevPlan(cb->dev));
  cb->built_at_step = s->step;
  cb->n_rebuilds++;
  cb->t_rebuild += Wall() - t0;
  PetscFunctionReturn(0);
}

// The host's message for the first failed phase of a frozen device step.
PetscErrorCode ReportFailure(Solver *s, const CudaScalars &sc)
{
  PetscFunctionBeginUser;
  s->step = sc.fail_step;
  s->t = sc.fail_t;
  int ph = -1;
  for (int k = 0; k < CUDA_PHASE_COUNT; ++k)
    if (sc.phase_status[k] & ~RC_STATUS_SINGULAR) {
      ph = k;
      break;
    }
  PetscCheck(ph >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "step %lld, t = %.6e s: the CUDA step failed without a phase flag", s->step, s->t);
  const int status = sc.phase_status[ph], first = sc.phase_first[ph];
  if (ph == CUDA_PHASE_PARTICLE_NAN) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FP, "step %lld, t = %.6e s: NaN in concrete particle %d (id %.0f, x0 = %g %g %g)", s->step, s->t, first,
            s->id[first], s->x0[3 * first], s->x0[3 * first + 1], s->x0[3 * first + 2]);
  }
  if (ph >= CUDA_PHASE_NODE_NAN0) {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FP, "step %lld, t = %.6e s: NaN at node %d of %s", s->step, s->t, first,
            s->bodies[ph - CUDA_PHASE_NODE_NAN0].body->name.c_str());
  }
  std::string where;
  int index = -1;
  if (ph == CUDA_PHASE_RATES) where = "the SPH rates";
  else if (ph == CUDA_PHASE_STRESS) where = "the concrete model";
  else if (ph >= CUDA_PHASE_CONTACT0 && ph < CUDA_PHASE_FEM0)
    where = "contact with " + s->bodies[s->contact_body[ph - CUDA_PHASE_CONTACT0]].body->name;
  else if (ph >= CUDA_PHASE_FEM0 && ph < CUDA_PHASE_BOND) where = s->bodies[ph - CUDA_PHASE_FEM0].body->name + " element", index = first;
  else if (ph == CUDA_PHASE_BOND) where = "the bond";
  else where = "the SPH momentum pass"; // CUDA_PHASE_MOMENTUM (the NaN phases returned above)
  const char *what = RcStatusDescription(status); // as CheckStatus in solver/step.cpp
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED, "step %lld, t = %.6e s: %s in %s%s%d (status 0x%x)", s->step, s->t, what, where.c_str(),
          index >= 0 ? " item " : "", index, status);
}

void CopyScalars(Solver *s, const CudaScalars &sc)
{
  s->e.internal = sc.internal, s->e.hourglass = sc.hourglass, s->e.av = sc.av, s->e.as = sc.as;
  s->e.contact = sc.contact, s->e.bond = sc.bond, s->e.external = sc.external;
  for (size_t b = 0; b < s->bodies.size(); ++b)
    for (int d = 0; d < 3; ++d) s->bodies[b].interface_force[d] = sc.interface_force[b][d], s->bodies[b].impulse[d] = sc.interface_impulse[b][d];
}

void AddTimings(CudaBackend *cb, const std::vector<double> &ms, const std::vector<const char *> &names, long long steps)
{
  if (cb->phase_ms.size() != ms.size()) cb->phase_ms.assign(ms.size(), 0.0), cb->phase_names = names;
  for (size_t k = 0; k < ms.size(); ++k) cb->phase_ms[k] += ms[k];
  cb->timed_steps += steps;
}

// Several ranks: a failed device step stops every rank (the others would
// wait for it in the next exchange); `failed` is the maximum over ranks.
PetscErrorCode FailureMpi(Solver *s)
{
  CudaBackend *cb = Get(s);
  PetscFunctionBeginUser;
  if (cb->sc.frozen) PetscCall(ReportFailure(s, cb->sc));
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED, "step %lld, t = %.6e s: the CUDA step failed on another rank", s->step, s->t);
}

// SyncScalars with several ranks: every step has run already (StepMpi
// resolves pauses before each step); the interface forces are summed over
// ranks (the replicated bond term is counted on rank 0 only). Collective.
PetscErrorCode SyncScalarsMpi(Solver *s)
{
  CudaBackend *cb = Get(s);
  PetscFunctionBeginUser;
  RC_DEVCALL(cb, CudaDevSync(cb->dev, &cb->sc));
  cb->n_syncs++;
  int failed = cb->sc.frozen;
  PetscCall(ParMax(s->mpi, &failed, 1));
  if (failed) PetscCall(FailureMpi(s));
  PetscCheck(cb->sc.step == s->step, PETSC_COMM_SELF, PETSC_ERR_PLIB, "CUDA backend: device at step %lld, host at step %lld", cb->sc.step,
             s->step);
  cb->sc_valid = true;
  cb->t_loop1 = Wall();
  cb->step1 = cb->sc.step;
  CopyScalars(s, cb->sc);
  std::vector<double> f;
  for (const BodyState &b : s->bodies) f.insert(f.end(), b.interface_force, b.interface_force + 3), f.insert(f.end(), b.impulse, b.impulse + 3);
  PetscCall(ParSum(s->mpi, f.data(), (int)f.size()));
  for (size_t b = 0; b < s->bodies.size(); ++b)
    for (int d = 0; d < 3; ++d) s->bodies[b].interface_force[d] = f[6 * b + d], s->bodies[b].impulse[d] = f[6 * b + 3 + d];
  if (cb->timing) {
    std::vector<const char *> names;
    std::vector<double> ms;
    long long steps;
    RC_DEVCALL(cb, CudaDevTimings(cb->dev, &names, &ms, &steps));
    AddTimings(cb, ms, names, steps);
  }
  PetscFunctionReturn(0);
}

// Waits for the device; a failed step becomes the host's error; steps held
// by a pause are rebuilt for and run again, so that the device has done
// every step the host counted.
PetscErrorCode SyncScalars(Solver *s)
{
  CudaBackend *cb = Get(s);
  PetscFunctionBeginUser;
  if (cb->mpi) {
    PetscCall(SyncScalarsMpi(s));
    PetscFunctionReturn(0);
  }
  RC_DEVCALL(cb, CudaDevSync(cb->dev, &cb->sc));
  cb->n_syncs++;
  for (;;) {
    if (cb->sc.frozen) PetscCall(ReportFailure(s, cb->sc));
    if (cb->sc.paused) {
      // a list went stale before the predicted rebuild: rebuild now when
      // steps wait to be run again, else before the next step
      cb->n_pauses++;
      if (cb->sc.step < s->step) {
        PetscCall(Rebuild(s, true));
        RC_DEVCALL(cb, CudaDevClearPause(cb->dev));
        cb->sc.paused = 0;
      } else {
        cb->rebuild_pending = cb->pause_pending = true;
      }
    }
    if (cb->sc.step >= s->step) break;
    const long long missing = s->step - cb->sc.step;
    for (long long k = 0; k < missing; ++k) RC_DEVCALL(cb, CudaDevStep(cb->dev));
    RC_DEVCALL(cb, CudaDevSync(cb->dev, &cb->sc));
  }
  PetscCheck(cb->sc.step == s->step, PETSC_COMM_SELF, PETSC_ERR_PLIB, "CUDA backend: device at step %lld, host at step %lld", cb->sc.step,
             s->step);
  cb->sc_valid = true;
  cb->since_sync = 0;
  cb->t_loop1 = Wall();
  cb->step1 = cb->sc.step;
  CopyScalars(s, cb->sc);
  if (cb->timing) {
    std::vector<const char *> names;
    std::vector<double> ms;
    long long steps;
    RC_DEVCALL(cb, CudaDevTimings(cb->dev, &names, &ms, &steps));
    AddTimings(cb, ms, names, steps);
  }
  PetscFunctionReturn(0);
}

// Rebuilds ahead of need: when, at the speeds of the last step, some particle
// or contact body could move past the lists' limits before the next
// synchronisation (four times that motion as a margin). The device still
// checks every step and pauses if a list does go stale.
PetscErrorCode RebuildIfDue(Solver *s)
{
  CudaBackend *cb = Get(s);
  const CudaScalars &sc = cb->sc;
  PetscFunctionBeginUser;
  // several ranks rebuild at the step they must (StepMpi), all together
  if (cb->mpi) PetscFunctionReturn(0);
  // maxima of a step before the last build measure from the old build positions
  if (cb->sc.step <= cb->built_at_step) PetscFunctionReturn(0);
  const double horizon = 4.0 * (cb->sync_interval + 1) * s->dt;
  const double dp = std::sqrt(CudaBitsToDoubleHost(sc.max_d2_particle)), vp = std::sqrt(CudaBitsToDoubleHost(sc.max_v2_particle));
  bool due = dp + horizon * vp > 0.5 * cb->setup.nl_skin;
  for (size_t k = 0; k < s->contacts.size() && !due; ++k) {
    const int b = s->contact_body[k];
    const double dn = std::sqrt(CudaBitsToDoubleHost(sc.max_d2_node[b])), vn = std::sqrt(CudaBitsToDoubleHost(sc.max_v2_node[b]));
    due = dp + dn + horizon * (vp + vn) >= s->contacts[k].par.margin;
  }
  if (due) cb->rebuild_pending = true;
  PetscFunctionReturn(0);
}
// ---- several MPI ranks, one GPU each (halo.hpp): the host step's exchanges
// around the device arrays

// Ghosts' fields of the given kind from the neighbours (SolverNeighbors'
// and SolverHaloMomentum's exchanges): packed on the device, exchanged
// through the host buffers of ParComm (parallel/par_comm.hpp), written into the ghost slots.
PetscErrorCode HaloRefresh(Solver *s, int kind)
{
  CudaBackend *cb = Get(s);
  ParComm &m = s->mpi;
  PetscFunctionBeginUser;
  const double t0 = Wall();
  const int stride = CudaDevHaloStride(cb->dev, kind);
  for (int side = 0; side < 2; ++side) m.sbuf[side].resize(m.send[side].size() * stride);
  RC_DEVCALL(cb, CudaDevHaloPack(cb->dev, kind, m.sbuf[0].data(), m.sbuf[1].data()));
  PetscCall(ParHaloSendRecv(&m, stride));
  RC_DEVCALL(cb, CudaDevHaloUnpack(cb->dev, kind, m.rbuf[0].data(), m.rbuf[1].data()));
  m.t_halo += Wall() - t0;
  PetscFunctionReturn(0);
}

// The rebuild of SolverNeighbors (collective): the owned positions come back
// (all of the state when some particle left its slab: SolverMigrate moves
// it on the host, and it goes up again), a new ghost set, the ghosts'
// fields, the device lists and the contact candidates. initial: the host
// arrays are current (set-up), nothing to bring back.
PetscErrorCode RebuildMpi(Solver *s, bool initial)
{
  CudaBackend *cb = Get(s);
  ParComm &m = s->mpi;
  PetscFunctionBeginUser;
  const double t0 = Wall();
  // positions for the slab test, the ghost selection and the contact search
  if (!initial) RC_DEVCALL(cb, CudaDevDownload(cb->dev, CUDA_DL_X | CUDA_DL_BODIES));
  int out;
  PetscCall(ParCountOutside(&s->mpi, s->x.data(), s->np, &out));
  // SolverMigrate carries (and may reorder) every rank's state arrays
  if (out > 0 && !initial) RC_DEVCALL(cb, CudaDevDownload(cb->dev, CUDA_DL_PARTICLES));
  const bool migrated = out > 0;
  if (migrated) PetscCall(SolverMigrate(s));
  PetscCall(SolverBuildGhostSet(s)); // host arrays: np owned + ghosts
  CudaParticleSet ps;
  ps.n_owned = s->np, ps.n_total = s->P.n_total, ps.P = s->P;
  ps.upload_state = migrated;
  ps.send[0] = &m.send[0], ps.send[1] = &m.send[1];
  ps.nrecv[0] = m.nrecv[0], ps.nrecv[1] = m.nrecv[1];
  if (migrated) {
    ps.midspan = s->midspan_particles;
    if (s->sections.on && s->sections.set.method == SECTION_METHOD_STRESS) ps.section_particles = s->sections.particles;
    if (s->has_bond) ps.bond_nbr_start = s->bond.nbr_start.data(), ps.bond_nbr = s->bond.nbr.data(), ps.bond_w = s->bond.w.data();
  }
  RC_DEVCALL(cb, CudaDevSetParticles(cb->dev, ps));
  PetscCall(HaloRefresh(s, CUDA_HALO_RATES));
  cb->t_rebuild += Wall() - t0;
  PetscCall(Rebuild(s, false)); // the host positions are current (downloaded, or migrated and uploaded)
  RC_DEVCALL(cb, CudaDevClearPause(cb->dev));
  PetscFunctionReturn(0);
}

// One step on several ranks, in SolverStep's order of exchanges: ghosts'
// rates fields (or the rebuild, when some rank's lists went stale or a
// contact list needs renewing: all ranks rebuild together, so that the lists'
// build positions stay those of the ghosts' owners), part 1 of the device
// step, the node contact forces and the bond's concrete motion summed over
// ranks with the ghosts' momentum fields, part 2.
PetscErrorCode StepMpi(Solver *s)
{
  CudaBackend *cb = Get(s);
  ParComm &m = s->mpi;
  PetscFunctionBeginUser;
  if (s->dt != cb->dt_uploaded) {
    RC_DEVCALL(cb, CudaDevSetDt(cb->dev, s->dt));
    cb->dt_uploaded = s->dt;
  }
  // the last step's flags: failure, and the pause that asks for new lists
  RC_DEVCALL(cb, CudaDevSync(cb->dev, &cb->sc));
  int flag[2] = {cb->sc.frozen, cb->sc.paused};
  PetscCall(ParMax(m, flag, 2));
  if (flag[0]) PetscCall(FailureMpi(s));
  PetscCheck(cb->sc.step == s->step, PETSC_COMM_SELF, PETSC_ERR_PLIB, "CUDA backend: device at step %lld, host at step %lld", cb->sc.step,
             s->step);
  if (flag[1]) {
    cb->n_pauses += cb->sc.paused ? 1 : 0;
    PetscCall(RebuildMpi(s, false));
  } else {
    PetscCall(HaloRefresh(s, CUDA_HALO_RATES));
  }
  RC_DEVCALL(cb, CudaDevStepPart1(cb->dev, &cb->mid));
  {
    const double t0 = Wall();
    PetscCall(ParSum(m, cb->mid.data(), (int)cb->mid.size()));
    m.t_body_reduce += Wall() - t0;
  }
  PetscCall(HaloRefresh(s, CUDA_HALO_MOMENTUM));
  RC_DEVCALL(cb, CudaDevStepPart2(cb->dev, cb->mid));
  PetscFunctionReturn(0);
}
} // namespace

bool CudaBackendCompiled() { return true; }

PetscErrorCode CudaBackendDeviceCount(int *count)
{
  char err[256] = {0};
  PetscFunctionBeginUser;
  CudaDevCount(count, err, sizeof(err));
  PetscFunctionReturn(0);
}

PetscErrorCode CudaBackendSetup(Solver *s)
{
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCheck(!s->cuda, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "CUDA backend: already set up");
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  CudaBackend *cb = new CudaBackend();
  s->cuda = cb;
  cb->mpi = size > 1; // one GPU per rank (halo.hpp)
  const CudaOptions &o = s->opt.cuda; // read at SolverCreate (CudaOptionsFromOptions)
  cb->device = o.device, cb->sync_interval = o.sync_interval;
  cb->graph = o.graph, cb->timing = o.timing, cb->debug = o.debug;
  const PetscBool device_set = o.device_set;
  int ndev = 0;
  char err[512] = {0};
  CudaDevCount(&ndev, err, sizeof(err));
  PetscCheck(ndev > 0, PETSC_COMM_WORLD, PETSC_ERR_SUP, "-backend cuda: no CUDA device available%s%s", err[0] ? ": " : "", err);
  if (!device_set) cb->device = ParDeviceIndex(s->mpi, ndev); // 0 on one rank
  PetscCheck(cb->device >= 0 && cb->device < ndev, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-cuda_device %" PetscInt_FMT ": expected 0..%d", cb->device, ndev - 1);
  PetscCheck(s->P.n_owned == s->P.n_total, PETSC_COMM_SELF, PETSC_ERR_SUP, "-backend cuda: ghost particles are not supported");

  CudaSetup &su = cb->setup;
  su.device = (int)cb->device;
  su.graph = cb->graph, su.timing = cb->timing, su.debug = cb->debug;
  su.sph = s->sph;
  su.concrete = s->concrete;
  su.particle_size = s->particle_size;
  su.gravity = s->set.gravity;
  su.nl_radius = 2.0 * s->sph.h; // as SolverStep's NeighborListBuild
  su.nl_skin = s->set.skin_factor * s->sph.spacing;
  su.np = s->np;
  su.P = s->P;
  su.bodies.resize(s->bodies.size());
  for (size_t b = 0; b < s->bodies.size(); ++b) su.bodies[b].fb = s->bodies[b].fb;
  su.contacts.resize(s->contacts.size());
  for (size_t k = 0; k < s->contacts.size(); ++k) {
    const ContactInterface &ci = s->contacts[k];
    CudaSetupContact &c = su.contacts[k];
    const FemBody &B = s->bodies[s->contact_body[k]].fb;
    c.par = ci.par, c.body = s->contact_body[k], c.nf = ci.surf.nf, c.quad = ci.surf.quad;
    c.face_min_mass.resize(c.nf);
    for (int f = 0; f < c.nf; ++f) c.face_min_mass[f] = ContactFaceMinFreeMass(B.fixed, B.mass, c.quad + 4 * f);
    PetscCheck(su.bodies[c.body].contact < 0, PETSC_COMM_SELF, PETSC_ERR_SUP, "-backend cuda: body %s has two contact interfaces",
               s->bodies[c.body].body->name.c_str());
    su.bodies[c.body].contact = (int)k;
  }
  CudaSetupBond &bd = su.bond;
  bd.on = s->has_bond;
  if (bd.on) {
    BondInterface &bi = s->bond;
    bd.body = s->model->cage, bd.law = bi.law, bd.par = bi.par, bd.nb = bi.nb;
    bd.node = bi.node.data(), bd.t = bi.t.data(), bd.area = bi.area.data(), bd.k_perp = bi.k_perp.data(), bd.c_perp = bi.c_perp.data();
    bd.nbr_start = bi.nbr_start.data(), bd.nbr = bi.nbr.data(), bd.w = bi.w.data(), bd.hist = bi.hist.data(), bd.F = bi.F.data();
  }
  su.midspan = s->midspan_particles;
  // section recorder, stress form (one rank: the owned set never changes)
  if (s->sections.on && s->sections.set.method == SECTION_METHOD_STRESS) su.section_particles = s->sections.particles;
  CudaScalars &in = su.init;
  std::memset(&in, 0, sizeof(in));
  in.t = s->t, in.dt = s->dt, in.dt_prev = s->dt_prev, in.step = s->step;
  in.internal = s->e.internal, in.hourglass = s->e.hourglass, in.av = s->e.av, in.as = s->e.as;
  in.contact = s->e.contact, in.bond = s->e.bond, in.external = s->e.external;
  // the impulses are global on the host: one rank carries them, the others' shares start from 0
  for (size_t b = 0; b < s->bodies.size(); ++b)
    for (int d = 0; d < 3; ++d) in.interface_impulse[b][d] = s->mpi.rank == 0 ? s->bodies[b].impulse[d] : 0.0;
  su.mpi = cb->mpi;
  su.body_share = s->mpi.body_share; // 1 on one rank

  if (CudaDevCreate(su, &cb->dev, err, sizeof(err))) SETERRQ(PETSC_COMM_WORLD, PETSC_ERR_LIB, "-backend cuda: %s", err);
  cb->dt_uploaded = s->dt;
  if (cb->mpi) PetscCall(RebuildMpi(s, true)); // ghosts (and a migration after a restart), lists
  else PetscCall(Rebuild(s, false));           // host arrays are current here
  {
    char name[256];
    size_t bytes, peak, total;
    CudaDevInfo(cb->dev, name, sizeof(name), &bytes, &peak, &total);
    PetscCall(PetscInfo(nullptr, "CUDA backend on %s: %.1f MB (%.0f B per particle), %zu neighbour pairs\n", name, bytes / 1e6,
                        s->np ? (double)bytes / s->np : 0.0, CudaDevNeighborPairs(cb->dev)));
  }
  cb->t_loop0 = cb->t_loop1 = Wall();
  cb->step0 = cb->step1 = s->step;
  PetscFunctionReturn(0);
}

PetscErrorCode CudaBackendStep(Solver *s)
{
  CudaBackend *cb = Get(s);
  PetscFunctionBeginUser;
  PetscCheck(cb, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "CUDA backend: CudaBackendSetup was not called");
  if (cb->mpi) {
    PetscCall(StepMpi(s));
    s->t += s->dt;
    s->dt_prev = s->dt;
    s->step++;
    s->particle_steps += s->P.n_owned;
    cb->sc_valid = false;
    PetscFunctionReturn(0);
  }
  if (cb->rebuild_pending) {
    PetscCall(Rebuild(s, true));
    if (cb->pause_pending) RC_DEVCALL(cb, CudaDevClearPause(cb->dev));
    cb->rebuild_pending = cb->pause_pending = false;
  }
  if (s->dt != cb->dt_uploaded) {
    RC_DEVCALL(cb, CudaDevSetDt(cb->dev, s->dt));
    cb->dt_uploaded = s->dt;
  }
  RC_DEVCALL(cb, CudaDevStep(cb->dev));
  // The host's clock advances as SolverStep's; the device's is checked at each sync.
  s->t += s->dt;
  s->dt_prev = s->dt;
  s->step++;
  s->particle_steps += s->P.n_owned;
  cb->sc_valid = false;
  if (++cb->since_sync >= cb->sync_interval || cb->timing) {
    PetscCall(SyncScalars(s));
    PetscCall(RebuildIfDue(s));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode CudaBackendDownload(Solver *s, unsigned need)
{
  CudaBackend *cb = Get(s);
  PetscFunctionBeginUser;
  PetscCheck(cb, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "CUDA backend: CudaBackendSetup was not called");
  if (need & CUDA_NEED_INSPECT) {
    if (CudaDevDownload(cb->dev, CUDA_DL_ALL))
      PetscCall(PetscPrintf(PETSC_COMM_SELF, "rcimpact: CUDA backend: the last state could not be brought back (%s)\n", CudaDevError(cb->dev)));
    PetscFunctionReturn(0);
  }
  PetscCall(SyncScalars(s));
  unsigned what = 0;
  if (need & CUDA_NEED_STABLE_DT) what |= CUDA_DL_BODIES;
  if (need & CUDA_NEED_HISTORY) what |= CUDA_DL_BODIES | CUDA_DL_MIDSPAN;
  if (need & CUDA_NEED_FIELDS) what |= CUDA_DL_PARTICLES | CUDA_DL_BODIES | CUDA_DL_BODY_STATE;
  if (need & CUDA_NEED_SCRATCH) what |= CUDA_DL_SCRATCH;
  if (need & CUDA_NEED_SECTIONS) {
    what |= CUDA_DL_SECTIONS | CUDA_DL_BODIES; // cage node positions and cell stresses (and the stress form's particles)
    if (s->sections.set.method == SECTION_METHOD_FORCE) what |= CUDA_DL_X | CUDA_DL_ACC; // every particle's x and SPH force
  }
  if (need & CUDA_NEED_REGIONS) what |= CUDA_DL_WORK | CUDA_DL_WORK_ZERO;
  if (what) RC_DEVCALL(cb, CudaDevDownload(cb->dev, what));
  if (need & CUDA_NEED_STABLE_DT) {
    // the active pairs, for ContactStableDt
    std::vector<CudaContactPair> pairs;
    for (size_t k = 0; k < s->contacts.size(); ++k) {
      RC_DEVCALL(cb, CudaDevContactPairs(cb->dev, (int)k, &pairs));
      ContactInterface &ci = s->contacts[k];
      ci.active.clear();
      for (const CudaContactPair &p : pairs) {
        ContactActive a;
        a.p = p.p, a.face = p.face, a.k = p.k;
        for (int q = 0; q < 4; ++q) a.N[q] = p.N[q];
        for (int q = 0; q < 3; ++q) a.F[q] = p.F[q];
        ci.active.push_back(a);
      }
      ci.power_apply = cb->sc.contact_power[k];
    }
  }
  PetscCall(RebuildIfDue(s));
  PetscFunctionReturn(0);
}

double CudaBackendSphStableDt(const Solver *s)
{
  const CudaBackend *cb = Get(s);
  if (s->P.n_owned == 0) return HUGE_VAL;
  const double vmax = std::sqrt(CudaBitsToDoubleHost(cb->sc.max_v2_particle));
  // min_i h / (c + |v_i|) is h / (c + max |v|): the operations are monotone.
  return s->sph.h / (ConcreteWaveSpeed(s->concrete) + vmax);
}

bool CudaBackendConcreteKineticEnergy(const Solver *s, double *ke)
{
  const CudaBackend *cb = Get(s);
  if (!cb || !cb->sc_valid) return false;
  *ke = cb->sc.ke_concrete;
  return true;
}

PetscErrorCode CudaBackendDescribeJson(const Solver *s, JsonWriter &w)
{
  const CudaBackend *cb = Get(s);
  PetscFunctionBeginUser;
  if (!cb || !cb->dev) PetscFunctionReturn(0);
  char name[256];
  size_t bytes, peak, total;
  CudaDevInfo(cb->dev, name, sizeof(name), &bytes, &peak, &total);
  w.BeginObject("cuda");
  w.String("device", name);
  w.Integer("device_index", cb->device);
  w.Integer("device_bytes", (long long)bytes);
  w.Integer("device_bytes_peak", (long long)peak);
  w.Number("device_bytes_per_particle", s->np ? (double)peak / s->np : 0.0);
  w.Integer("device_memory_total", (long long)total);
  w.Integer("neighbor_pairs", (long long)CudaDevNeighborPairs(cb->dev));
  w.Integer("list_rebuilds", cb->n_rebuilds);
  w.Integer("pauses", cb->n_pauses);
  w.Integer("syncs", cb->n_syncs);
  w.Integer("sync_interval", cb->sync_interval);
  w.Bool("graph", cb->graph && !cb->timing && !cb->debug && !cb->mpi); // several ranks: no graph
  w.Number("rebuild_wall_s", cb->t_rebuild);
  w.Number("contact_search_host_wall_s", cb->t_contact_host);
  {
    // the step loop alone (no setup, no field output): what the benchmark reports
    const double wall = cb->t_loop1 - cb->t_loop0;
    const long long steps = cb->step1 - cb->step0;
    w.Integer("loop_steps", steps);
    w.Number("loop_wall_s", wall);
    w.Number("loop_ms_per_step", steps > 0 ? 1e3 * wall / steps : 0.0);
    w.Number("loop_particle_steps_per_s", wall > 0 ? (double)steps * s->np / wall : 0.0);
  }
  if (cb->timing && cb->timed_steps > 0) {
    w.BeginObject("phase_ms_per_step");
    for (size_t k = 0; k < cb->phase_ms.size(); ++k) w.Number(cb->phase_names[k], cb->phase_ms[k] / cb->timed_steps);
    w.EndObject();
  }
  w.EndObject();
  PetscFunctionReturn(0);
}

PetscErrorCode CudaBackendReport(Solver *s)
{
  CudaBackend *cb = Get(s);
  PetscFunctionBeginUser;
  if (!cb || !cb->dev) PetscFunctionReturn(0);
  char name[256];
  size_t bytes, peak, total;
  CudaDevInfo(cb->dev, name, sizeof(name), &bytes, &peak, &total);
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "rcimpact: CUDA on %s: %.1f MB peak (%.0f B per particle), %zu neighbour pairs, %lld list rebuilds (%.3f s, host contact search %.3f s), %lld pauses\n",
                        name, peak / 1e6, s->np ? (double)peak / s->np : 0.0, CudaDevNeighborPairs(cb->dev), cb->n_rebuilds, cb->t_rebuild,
                        cb->t_contact_host, cb->n_pauses));
  if (cb->timing && cb->timed_steps > 0) {
    double tot = 0.0;
    for (double m : cb->phase_ms) tot += m;
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "| phase | ms/step | share |\n| --- | --- | --- |\n"));
    for (size_t k = 0; k < cb->phase_ms.size(); ++k)
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "| %s | %.4f | %.1f%% |\n", cb->phase_names[k], cb->phase_ms[k] / cb->timed_steps,
                            tot > 0 ? 100.0 * cb->phase_ms[k] / tot : 0.0));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "| total (events) | %.4f | %lld steps |\n", tot / cb->timed_steps, cb->timed_steps));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode CudaBackendDestroy(Solver *s)
{
  PetscFunctionBeginUser;
  CudaBackend *cb = Get(s);
  if (cb) {
    CudaDevDestroy(cb->dev);
    delete cb;
  }
  s->cuda = nullptr;
  PetscFunctionReturn(0);
}

#else // ---------------------------------------------------------------- built without CUDA

#define RC_NO_CUDA() SETERRQ(PETSC_COMM_WORLD, PETSC_ERR_SUP, "-backend cuda: rcimpact was built without CUDA (configure with nvcc on the PATH, RCIMPACT_CUDA=ON)")

bool CudaBackendCompiled() { return false; }
PetscErrorCode CudaBackendDeviceCount(int *count)
{
  *count = 0;
  return 0;
}
PetscErrorCode CudaBackendSetup(Solver *) { RC_NO_CUDA(); }
PetscErrorCode CudaBackendStep(Solver *) { RC_NO_CUDA(); }
PetscErrorCode CudaBackendDownload(Solver *, unsigned) { RC_NO_CUDA(); }
double CudaBackendSphStableDt(const Solver *) { return HUGE_VAL; }
bool CudaBackendConcreteKineticEnergy(const Solver *, double *) { return false; }
PetscErrorCode CudaBackendDescribeJson(const Solver *, JsonWriter &) { return 0; }
PetscErrorCode CudaBackendReport(Solver *) { return 0; }
PetscErrorCode CudaBackendDestroy(Solver *s)
{
  s->cuda = nullptr;
  return 0;
}

#endif
