"""The pieces every load path shares (sec. 4.3): one equilibrium, the failure rule, breaking
and re-stabilising, recording a row, the notes, the stop test, and the frozen record at the end.
The strain-stepping loop (stepping.py) and the event-driven loop (events.py) are written with
these and nothing else."""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ..elements.base import ElementModel
from ..loading import Grips
from ..outcomes import Note, Outcome
from ..scene import Scene
from ..solve.constraints import Constraints, Equilibrium
from ..solve.factor import StiffnessCache
from ..solve.loads import DeadLoaded
from ..solve.methods import METHODS
from ..solve.updates import broken_count
from .grips import firm_nodes, held_by_grips, lateral_strain, load_path_gap, reaction, stabilise
from .record import HISTORY_COLUMNS, Breaks, History, Progress, RunRecord

# the exact energy's forces carry a round-off of ~eps k a per element, a residual floor of
# ~ROUNDOFF_FLOOR / |strain| that no iteration goes below (derivations.md)
ROUNDOFF_FLOOR = 64 * np.finfo(float).eps
# a grip force below this fraction of the typical element force k a |strain| is a mechanism's:
# the elements joining the grips carry the load only through the residual stiffness or the
# solvers' regularisation (1e-10 of k); a rigid sample carries more than 1e-3 of it
RIGID = 1e-6


class Driver:
    """The state of one load path and the operations on it."""

    def __init__(self, scene: Scene, model: ElementModel, grips: Grips, method: str, progress,
                 samples=None, ordering: str = "metis"):
        self.scene = scene
        self.model = model
        self.grips = grips
        self.method = METHODS[method]
        self.ordering = ordering
        self.solver = self.method.solver(scene.solver, ordering)
        self.progress = progress
        self.constraints = stabilise(model, grips, model.zeros(), 0.0)
        # small-displacement methods: broken elements keep a residual stiffness, the free set
        # is fixed and one factor is updated (solve/updates.py); the exact energy re-pins
        # what breaks leave loose and preconditions with a refreshed factor
        self.fixed_pattern = self.solver.fixed_pattern
        # a fixed pattern keeps one structure for the run: its analysis may serve the next
        # point of the process on the same structure (drive/sample.py SampleCache)
        self.samples, self.structure, analysis = samples, None, None
        if samples is not None and self.fixed_pattern:
            self.structure = samples.structure(scene, model.dofs, self.constraints.fixed,
                                               ordering)
            analysis = samples.take_factor(self.structure)
        self.system = self.solver.system(model, self.constraints, analysis)
        # what the solvers minimise: the model's energy, less a confining pressure's work
        self._pressure = scene.mode.dead_loads(model, scene.loading)
        self.loaded = model if self._pressure is None else DeadLoaded(model, self._pressure)
        self._shed_pressure()
        self.factorisations = 0
        self.unit_force = model.unit_force()
        self.history = History()
        self.breaks = Breaks()
        self.broken_step = np.full(model.network.n_elements, -1, dtype=np.int64)
        self.u_elastic = None
        self.elastic_end_forces = None
        self.carrying = np.zeros(model.n_nodes, dtype=bool)
        self.status = "completed"  # how the run ended, for people
        self.reason = Outcome.REACHED_END  # and by name (lem.outcomes)
        self.notes: list[Note] = []  # what a user must read: only through note()
        self._said: set[str] = set()
        self.peak = 0.0
        self.n_broken = 0
        self._floor_noted = False
        self.path_checked = False  # the first strain's response tested for a mechanism
        self._gauge = scene.mode.gauge(model, scene)
        self.checkpoint_to = None  # a lem.drive.checkpoint.Checkpoint, or None
        self._started = time.perf_counter()
        self._elapsed_before = 0.0  # s computed before a resume
        self._first_broken = broken_count(model)  # failure events before any (none)
        # a unilateral platen's nodes that left it (lem.drive.contact), in the order they left
        self.released = np.zeros(model.n_nodes, dtype=bool)
        self.contact_changes = 0

    def _shed_pressure(self) -> None:
        """A confining pressure acts on the side nodes still joined to both grips and held
        firmly by their own elements: a node a crack cuts off, or leaves on a hinge, sheds its
        load (it would be pushed away, resisted by nothing but the residual stiffness)."""
        if self._pressure is not None:
            held = held_by_grips(self.model, self.grips) & firm_nodes(self.model)
            self.loaded.dead_load = np.where(held[:, None], self._pressure, 0.0)

    def note(self, name: str, text: str) -> None:
        """Add a note for the user (each text once): the one way notes enter a run."""
        if all(n.text != text for n in self.notes):
            self.notes.append(Note(name, text))

    def end(self, reason: Outcome, status: str) -> None:
        """How the run ended: by name and in words."""
        self.reason, self.status = reason, status

    # ---- a load path -----------------------------------------------------------------------
    def no_load_path(self) -> bool:
        """Before any equilibrium: end the run if no chain of elements joins the grips."""
        gap = load_path_gap(self.model, self.grips)
        if gap is not None:
            self.end(Outcome.NO_LOAD_PATH, f"no load path between the grips: {gap}")
        return gap is not None

    def mechanism(self, stress: float, strain: float, before: tuple = (0.0, 0.0)) -> bool:
        """After the first equilibrium under strain: end the run if the grip force it took is
        a mechanism's (below RIGID of k a |strain|; ``before``: the strain and stress of the
        row it started from, a confining pressure's)."""
        force = abs(stress - before[1]) * self.grips.width
        typical = self.unit_force * abs(strain - before[0])
        if force >= RIGID * typical:
            return False
        self.end(Outcome.NO_LOAD_PATH,
                 f"no load path between the grips: the elements joining them form a mechanism "
                 f"(the grip force at strain {strain:.3g} is {force / typical:.2g} of the "
                 f"typical element force k a |strain|, below {RIGID:g}): past rigidity "
                 "percolation (springs: lattice.beta above about 0.34; beams carry bending "
                 "further), or a sample held by hinges")
        return True

    def collapses(self, u_failed: np.ndarray, u_settled: np.ndarray) -> bool:
        """An equilibrium failed under dead loads after breaks, its last iterate a spacing or
        more from the last converged state: the dead loads drive the cracked sample apart and
        no equilibrium carries them (a collapse, the failure of a load-controlled test). A
        solver that stalls near a state (a shortfall, not the sample's) moves less."""
        if self._pressure is None or self.n_broken == 0:
            return False
        d = self.model.length_dofs
        moved = np.abs(u_failed[:, :d] - u_settled[:, :d]).max(initial=0.0)
        return bool(moved > self.model.network.spacing)

    # ---- equilibrium -----------------------------------------------------------------------
    def equilibrium(self, constraints: Constraints, u: np.ndarray,
                    force_scale: float) -> Equilibrium:
        tol = self.scene.solver.tol
        if not self.model.linear:
            floor = ROUNDOFF_FLOOR * self.unit_force / force_scale
            if floor > tol:
                tol = floor
                if not self._floor_noted:
                    self._floor_noted = True
                    self.note(
                        "tol_floor", f"solver.tol {self.scene.solver.tol:g} is below the round-off floor of "
                        f"the exact energy at strain {constraints.scale:.3g} ({floor:.2g} = 64 "
                        "eps / |strain|): such equilibria converged to the floor")
        eq = self.solver(self.loaded, self.system, constraints, u, tol, force_scale)
        if self.loaded is not self.model:  # record the elastic energy stored, not U - f.u
            eq = replace(eq, energy=eq.energy + float(np.vdot(self.loaded.dead_load, eq.u)))
        if eq.converged and eq.remark and eq.remark not in self._said:
            self._said.add(eq.remark)  # said once, with its first occurrence
            self.note("solver_remark", f"from strain {constraints.scale:.4g} on: {eq.message}")
        return eq

    def report(self, unit: str, done: int, total: int | None, strain: float,
               stress: float) -> None:
        """Hand the progress callback (if any) where the run stands."""
        if self.progress is not None:
            self.progress(Progress(unit, done, total, abs(strain), self.scene.loading.max_strain,
                                   stress, self.n_broken))

    def gauge(self, u: np.ndarray) -> float:
        """The test's gauge at ``u`` (a notched beam's CMOD), NaN where it has none."""
        g = self._gauge
        return np.nan if g is None else float(u[g.node_b, g.column] - u[g.node_a, g.column])

    def lateral(self, u: np.ndarray) -> float:
        """The free sides' strain across the load (mechanical families; NaN for fuses)."""
        return lateral_strain(u, self.model, self.grips) if self.model.length_dofs else np.nan

    def stress(self, eq: Equilibrium) -> float:
        """Grip reaction over the width (eq. 2): stress, or current density for fuses."""
        return reaction(eq.grad, self.grips) / self.grips.width

    def elastic_state(self, u: np.ndarray) -> None:
        """Keep the first equilibrium before any break: E and nu are measured on it."""
        if self.u_elastic is None:
            self.u_elastic = u.copy()
            self.carrying = self.model.carrying_nodes(u)
            if self.model.network.particles is not None and self.model.length_dofs:  # contacts (post/contacts.py)
                self.elastic_end_forces = self.model.end_forces(u)

    # ---- failure ---------------------------------------------------------------------------
    def critical(self, u: np.ndarray) -> tuple[np.ndarray, float]:
        """Elements to break now by the failure rule (sec. 4.3: all with index > 1, or only the
        one with the largest index) and that largest index over the intact elements."""
        index = self.model.failure_index(u)
        index[~self.model.intact] = -np.inf
        best = int(np.argmax(index)) if index.size else 0
        largest = float(index[best]) if index.size else -np.inf
        if self.scene.failure.rule == "most-critical":
            chosen = np.array([best]) if largest > 1.0 else np.empty(0, dtype=np.int64)
        else:
            chosen = np.flatnonzero(index > 1.0)
        return chosen, largest

    def break_elements(self, elements: np.ndarray, stamp: int, u: np.ndarray, scale: float,
                       stress: float, energy: float) -> None:
        """Break, log, and (exact energy) re-stabilise; the factor is rebuilt only if the free
        set changed.
        ``energy`` is the elastic energy of the state they broke from; the energy released is
        completed by :meth:`settled` at the next equilibrium."""
        b = self.breaks
        b.pending = (len(b.element), elements.size, energy)
        b.element.extend(int(e) for e in elements)
        b.stress.extend([stress] * elements.size)
        b.energy_released.extend([np.nan] * elements.size)
        self.model.onset(elements, u)
        broke = self.model.fail(elements)  # a softening element may only lose a tooth
        b.tooth.extend(int(k) for k in np.where(self.model.intact[elements],
                                                self.model.tooth[elements], self.model.teeth))
        self.broken_step[broke] = stamp
        self.n_broken += broke.size
        self._shed_pressure()
        if self.fixed_pattern:  # the residual stiffness keeps it definite (solve/updates.py)
            c = self.constraints
            self.constraints = Constraints(c.fixed, c.template, scale)
            return
        new = stabilise(self.model, self.grips, u, scale)
        if not np.array_equal(new.fixed, self.constraints.fixed):
            self.factorisations += self.system.factorisations
            self.system = StiffnessCache(self.model, new)
        self.constraints = new

    def change_contact(self, node: int, release: bool) -> None:
        """A unilateral platen lets ``node`` go (``release``) or takes it back: its dof along
        the load freed or held again, the factor made afresh on the new free set (a handful of
        times a run: the platen's nodes)."""
        self.released[node] = release
        self.contact_changes += 1
        self._set_contact()

    def _set_contact(self) -> None:
        base, c, d = self.grips.constraints, self.constraints, self.model.dofs
        fixed, template = c.fixed.copy(), c.template.copy()
        dofs = d * self.grips.loaded_grip + self.grips.load_column
        fixed[dofs] = base.fixed[dofs] & ~self.released[self.grips.loaded_grip]
        template[dofs] = np.where(fixed[dofs], base.template[dofs], 0.0)
        self.constraints = Constraints(fixed, template, c.scale)
        self.factorisations += self.system.factorisations
        self.system = self.solver.system(self.model, self.constraints)
        self.structure = None  # another free set: its analysis serves no other point

    def settled(self, energy: float) -> None:
        """The equilibrium after a break at the same load: share out the energy released."""
        b = self.breaks
        if b.pending:
            first, count, before = b.pending
            b.energy_released[first:first + count] = [(before - energy) / count] * count
            b.pending = ()

    # ---- checkpoints -----------------------------------------------------------------------
    def checkpoint(self, loop: dict) -> None:
        """Between two steps or events: hand the state to the checkpoint if one is due
        (``loop``: where the load path's loop goes on from, lem.drive.stepping/events)."""
        if self.checkpoint_to is not None and self.checkpoint_to.due():
            state = self.snapshot()
            state.update({f"loop.{k}": v for k, v in loop.items()})
            self.checkpoint_to.save(state)

    def snapshot(self) -> dict:
        """The run's state between two steps or events, as arrays and plain values: what a
        fresh driver of the same scene needs (:meth:`restore`) to go on bit for bit."""
        h, b, c = self.history, self.breaks, self.constraints
        state = {f"history.{name}": np.asarray(getattr(h, name)) for name in HISTORY_COLUMNS}
        state.update({
            "breaks.element": np.asarray(b.element, dtype=np.int64),
            "breaks.tooth": np.asarray(b.tooth, dtype=np.int64),
            "breaks.stress": np.asarray(b.stress, dtype=float),
            "breaks.energy_released": np.asarray(b.energy_released, dtype=float),
            "breaks.pending": list(b.pending), "broken_step": self.broken_step,
            "carrying": self.carrying, "dormant": self.model.dormant,
            "constraints.fixed": c.fixed, "constraints.template": c.template,
            "constraints.scale": c.scale, "status": self.status, "reason": int(self.reason),
            "notes": [n.text for n in self.notes], "note_names": [n.name for n in self.notes],
            "said": sorted(self._said), "peak": self.peak, "n_broken": self.n_broken,
            "floor_noted": self._floor_noted, "factorisations": self.factorisations,
            "contact.released": self.released, "contact.changes": self.contact_changes,
            "elapsed": self._elapsed_before + time.perf_counter() - self._started})
        state.update({f"model.{k}": v for k, v in self.model.softening_state().items()})
        for name in ("u_elastic", "elastic_end_forces"):
            if getattr(self, name) is not None:
                state[name] = getattr(self, name)
        state.update({f"system.{k}": v for k, v in self.system.snapshot().items()})
        return state

    def restore(self, state: dict) -> dict:
        """Bring this fresh driver (same scene, same sample) to a snapshot: the breaks replayed
        onto the model in their order, the solver's factor remade as it was (lem.solve), the
        records put back. Returns the loop's state."""
        order = np.asarray(state["breaks.element"], dtype=np.int64)
        self.model.restore_softening({k[6:]: v for k, v in state.items()
                                      if k.startswith("model.")})
        done = [self._first_broken]

        def break_to(count: int) -> None:
            first, last = done[0] - self._first_broken, count - self._first_broken
            if last > first:
                if self.model.teeth == 1:
                    self.model.break_elements(order[first:last])
                else:  # event by event: an element may lose several teeth in a batch
                    for element in order[first:last]:
                        self.model.fail(np.array([element]))
                done[0] = count

        system = {k[7:]: v for k, v in state.items() if k.startswith("system.")}
        released = np.asarray(state.get("contact.released", self.released), dtype=bool)
        if released.any():  # the platen's contact as it was: its free set and a fresh system
            self.released = released.copy()
            self._set_contact()
        self.contact_changes = int(state.get("contact.changes", 0))
        if not self.fixed_pattern:  # the cache of the constraints it was made for
            self.system = self.solver.system(
                self.model, Constraints(np.asarray(system["fixed"], dtype=bool),
                                        np.asarray(system["template"], dtype=float)))
        self.system.restore(system, break_to)
        break_to(self._first_broken + order.size)
        dormant = np.asarray(state["dormant"], dtype=bool)
        if not np.array_equal(dormant, self.model.dormant):
            self.model.set_dormant(dormant)
        self._shed_pressure()
        self.constraints = Constraints(np.asarray(state["constraints.fixed"], dtype=bool),
                                       np.asarray(state["constraints.template"], dtype=float),
                                       float(state["constraints.scale"]))
        for name in HISTORY_COLUMNS:
            setattr(self.history, name, np.asarray(state[f"history.{name}"]).tolist())
        self.breaks.element = order.tolist()
        self.breaks.tooth = np.asarray(state["breaks.tooth"], dtype=np.int64).tolist()
        self.breaks.stress = np.asarray(state["breaks.stress"]).tolist()
        self.breaks.energy_released = np.asarray(state["breaks.energy_released"]).tolist()
        pending = state["breaks.pending"]
        self.breaks.pending = (int(pending[0]), int(pending[1]), float(pending[2])) if pending else ()
        self.broken_step = np.asarray(state["broken_step"], dtype=np.int64).copy()
        self.carrying = np.asarray(state["carrying"], dtype=bool).copy()
        self.u_elastic = state.get("u_elastic")
        self.elastic_end_forces = state.get("elastic_end_forces")
        self.status, self.reason = state["status"], Outcome(int(state["reason"]))
        self.notes = [Note(n, t) for n, t in zip(state["note_names"], state["notes"])]
        self._said, self._floor_noted = set(state["said"]), bool(state["floor_noted"])
        self.peak, self.n_broken = float(state["peak"]), int(state["n_broken"])
        self.factorisations = int(state["factorisations"])
        self._elapsed_before = float(state["elapsed"])
        self._started = time.perf_counter()
        return {k[5:]: v for k, v in state.items() if k.startswith("loop.")}

    # ---- records ---------------------------------------------------------------------------
    def record(self, strain, stress, elastic, energy, iterations, cycles, residual,
               outcome: Outcome, t0, lateral=np.nan, gauge=np.nan) -> None:
        """One row of the history; ``outcome``: how its equilibria ended (CONVERGED, or why
        the last did not)."""
        h = self.history
        h.outcome.append(int(outcome))
        h.failures.append(self.model.failures)
        h.gauge.append(gauge)
        h.lateral_strain.append(lateral)
        h.strain.append(strain)
        h.stress.append(stress)
        h.elastic_stress.append(elastic)
        h.energy.append(energy)
        h.n_broken.append(self.n_broken)
        h.iterations.append(iterations)
        h.cycles.append(cycles)
        h.residual.append(residual)
        h.converged.append(outcome is Outcome.CONVERGED)
        h.wall_time.append(time.perf_counter() - t0)

    def stop(self, stress: float, where: str) -> bool:
        """Stop once elements broke and the stress fell below failure.stop_stress_ratio of its
        peak (sets the status)."""
        ratio = self.scene.failure.stop_stress_ratio
        if (ratio > 0 and self.peak > 0 and self.n_broken > 0
                and abs(stress) <= ratio * self.peak):
            self.end(Outcome.SAMPLE_FAILED,
                     f"sample failed: stress fell below {ratio:g} of its peak at {where}")
            return True
        return False

    def finish(self, u: np.ndarray, gradient: np.ndarray, method: str, reason: str,
               t_start: float, overshoot: float = 0.0) -> RunRecord:
        """Freeze the run: the history, the final and first states and what the elements carry
        in them (computed here, once: post-processing reads the record only)."""
        wall_time = self._elapsed_before + time.perf_counter() - t_start
        model = self.model
        if self.structure is not None:
            self.samples.keep_factor(self.structure, self.system.analysed_factor())
        u_elastic = np.full_like(u, np.nan) if self.u_elastic is None else self.u_elastic
        forces = model.forces(u)
        mechanical = model.length_dofs >= 2
        return RunRecord(
            scene=self.scene, network=model.network, grips=self.grips, family=model.family,
            dofs=model.dofs, length_dofs=model.length_dofs, linear=model.linear,
            quantities=dict(self.scene.mode.quantities(model.quantities)),
            node_variables=model.node_variables,
            force_variables=model.force_variables, threshold_units=model.threshold_units,
            threshold=model.threshold,
            properties={model.property_key: model.property_values},
            section_width=model.section_width(), sample_size=model.sample_size(),
            thickness=model.thickness, teeth=model.teeth, element_damage=model.damage(),
            fracture_area_ratio=model.fracture_area_ratio(),
            saw_tooth_ripple=model.saw_tooth_ripple(),
            history=self.history.frozen(),
            breaks=self.breaks.frozen(), broken_step=self.broken_step, u_final=u,
            gradient=gradient, forces=forces, chords=model.chords(u) if mechanical else None,
            end_forces=model.end_forces(u, forces) if mechanical else None,
            u_elastic=u_elastic, elastic_carrying=self.carrying,
            elastic_end_forces=self.elastic_end_forces, method=method, method_reason=reason,
            ordering=self.ordering if self.fixed_pattern else "metis",
            status=self.status, reason=self.reason, notes=tuple(self.notes),
            factorisations=self.factorisations + self.system.factorisations,
            updates=self.system.updates, wall_time=wall_time, step_overshoot=overshoot)
