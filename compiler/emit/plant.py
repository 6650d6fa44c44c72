"""Plant-script emitter: `plant.py`, a standalone pydrake simulation of both designs.

The script (depends on pydrake, numpy and matplotlib only) sits next to `original.sdf` and
`balanced.sdf`, builds a discrete SAP MultibodyPlant of each (gravity off), drives every
input joint at the spec's constant speed through its own PD-controlled actuator, starts a
quarter period before the initial configuration from the kinematically consistent joint
positions and velocities there (a warm-up), and records, over whole periods from the
initial configuration on, the wrench at the ground weld (the shaking force and moment) and
the input torques.
`compiler.verify.dynamic` imports the very same file and calls its `simulate`, so the
artifact users run is the one verified.

A serial arm (`render_arm_plant`) gets the step-response script of the same template
(templates/plant.py.j2 with `arm`): one joint steps under a PD loop per joint, gravity on;
`compiler.verify.arm_check` runs it.

A mechanism driven by a prescribed output pose (a parallel robot) drives its actuated
joints by their tabulated motion along the trajectory instead (the simulation pass's
`TabulatedDrive`), from the trajectory's start at rest.

The gains, initial states, time step and warm-up are the simulation pass's
(`compiler.passes.simulation`); this module only formats them. Every constant reaches the
script through the `py` filter (repr); the block that holds them is fenced with
`# fmt: off` / `# fmt: on` so the formatter keeps repr's quoting.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

from compiler.emit.escape import fmt
from compiler.emit.templates import render
from compiler.ir.config import LoadedSpec
from compiler.ir.derivation import Derivation
from compiler.ir.mechanism import Mechanism
from compiler.ir.names import WELD_JOINT
from compiler.ir.simulation import SimulationChoices
from compiler.ir.stages import Stage
from compiler.passes.actuators import ARM_PD_BANDWIDTH

if TYPE_CHECKING:
    from compiler.pipeline import ArmCompileResult


class CompiledDesign(Protocol):
    """What the plant emitter and the verifier read from `compiler.pipeline.CompileResult`."""

    @property
    def spec(self) -> LoadedSpec: ...

    @property
    def original(self) -> Mechanism: ...

    @property
    def balanced(self) -> Mechanism: ...

    @property
    def derivation(self) -> Derivation: ...

    @property
    def simulation(self) -> SimulationChoices: ...

    @property
    def stages(self) -> tuple[Stage, ...]: ...  # original, ..., balanced


def render_plant(result: CompiledDesign) -> str:
    """The text of `plant.py` for a compile result (the simulation pass's choices)."""
    sim = result.simulation
    models = tuple(s.name for s in result.stages)  # one model per design stage
    return render(
        "plant.py.j2",
        arm=False,
        mechanism=result.spec.name,
        models=models,
        inputs=tuple((a.joint, a.speed, a.angle0, a.kp, a.kd) for a in sim.actuators),
        period=sim.period,
        law=sim.law,
        weld_joint=WELD_JOINT,
        cycles=sim.cycles,
        time_step=sim.time_step,
        warmup=sim.warmup_turns,
        initial_state=tuple((m, sim.model(m).initial_state) for m in models),
        table=sim.tabulated,  # a pose drive's actuated joints (None: inputs at speed or law)
        prismatic=tuple(
            a.joint for a in sim.actuators if result.balanced.joint(a.joint).kind == "prismatic"
        ),
    )


def render_arm_plant(result: ArmCompileResult) -> str:
    """The text of `plant.py` for a serial arm: a step in one joint of both arms under
    independent PD loops per joint, tuned to the balanced arm's decoupled constants."""
    dec = result.state.need_decoupling()
    arm = result.spec.arm
    v = result.spec.verify
    return render(
        "plant.py.j2",
        arm=True,
        name=arm.name,
        joints=arm.joints,
        units=tuple("m" if lk.kind == "prismatic" else "rad" for lk in arm.links),
        gravity=tuple(float(g) for g in arm.gravity),
        k=tuple(float(fmt(k)) for k in dec.k_values),
        loads=tuple(float(fmt(x)) if x else 0.0 for x in dec.loads),
        bandwidth=ARM_PD_BANDWIDTH,
        step_joint=arm.joints[v.step_joint],
        step=v.step,
        duration=v.duration,
        time_step=v.time_step,
    )
