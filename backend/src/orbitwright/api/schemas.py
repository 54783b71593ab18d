"""Request and response models of API v1 (degrees and km at this boundary)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag

from orbitwright.plan.schema import (
    Component,
    InitialAttitude,
    MagneticControl,
    MomentRow,
    Orbit,
    Plan,
)

RegionName = Literal["lagrange", "debra_delp", "unstable"]
ModeName = Literal["pitch", "roll_yaw_divergent", "roll_yaw_oscillatory"]
StatusName = Literal["pass", "warn", "fail"]


class _In(BaseModel):
    model_config = ConfigDict(extra="forbid")


# -- stability -------------------------------------------------------------------------------


Vec3 = Annotated[list[float], Field(min_length=3, max_length=3)]
"""A vector in a response (inputs carry their own bounds, see orbitwright.plan.schema). A
list of three rather than a tuple, so that the OpenAPI schema has no ``prefixItems``, which
some OpenAPI 3.1 tools (Schemathesis 4) mis-read."""
Tensor = Annotated[list[Vec3], Field(min_length=3, max_length=3)]
Diagonal = MomentRow
TensorIn = tuple[MomentRow, MomentRow, MomentRow]
Pair = Annotated[list[float], Field(min_length=2, max_length=2)]


def _inertia_form(v: Any) -> str:
    return "tensor" if isinstance(v, list | tuple) and v and isinstance(v[0], list | tuple) \
        else "diagonal"


InertiaInput = Annotated[
    Annotated[TensorIn, Tag("tensor")] | Annotated[Diagonal, Tag("diagonal")],
    Discriminator(_inertia_form),
]


class StabilityRequest(_In):
    """Inertia about the system CG (3×3 tensor, or principal moments [Ix, Iy, Iz])."""

    inertia_kg_m2: InertiaInput = Field(
        description="3×3 inertia tensor about the system CG in structure axes, or its diagonal "
        "[Ix, Iy, Iz], kg·m²."
    )
    orbit: Orbit
    initial_attitude: InitialAttitude | None = None


class Frequencies(BaseModel):
    pitch: float | None = Field(description="Ω√(3k_pitch), rad/s; null where pitch is unstable.")
    roll_yaw: Annotated[list[float], Field(min_length=2, max_length=2)] | None = Field(
        description="The two roll-yaw frequencies (higher first), rad/s; null where unstable."
    )


class RateLimits(BaseModel):
    roll: float
    pitch: float
    yaw: float


class InitialAttitudeCheck(BaseModel):
    """Whether an initial attitude and rate are inside the limits of paper §II.B."""

    within_limits: bool
    offset_within_limit: bool
    rates_within_limits: bool
    libration_offset_deg: Vec3 = Field(
        description="Attitude of the principal axes relative to LVLH at t = 0 [roll, pitch, yaw]."
    )
    rate_limits_deg_s: RateLimits = Field(
        description="Pitch: exact bound Ω√(3k_pitch)|cos θ₀| (PHYSICS.md §4); roll, yaw: paper "
        "eq. (12) estimates."
    )
    rate_ratios: RateLimits = Field(description="|rate| / limit on each axis (< 1 is inside).")


class StabilityResponse(BaseModel):
    k_roll: float
    k_pitch: float
    k_yaw: float
    pitch_stable: bool
    roll_yaw_stable: bool
    region: RegionName
    failing_mode: ModeName | None = Field(description="The first failing mode, null if stable.")
    failing_modes: list[ModeName]
    margin: float = Field(
        description="The stability condition closest to failing, as a dimensionless ratio "
        "(Lagrange: min(k_pitch, k_yaw)): positive inside a stable region, zero on a "
        "boundary, negative outside."
    )
    on_boundary: bool = Field(description="|margin| within the boundary band (neutral).")
    natural_frequencies_rad_s: Frequencies
    rate_limits_deg_s: RateLimits = Field(description="Paper eqs. (11)-(12) at θ₀ = 0.")
    orbit_rate_rad_s: float
    orbit_period_s: float
    principal_moments_kg_m2: Vec3
    principal_axes: Tensor = Field(
        description="Row k: the principal axis assigned to structure axis k (x, y, z)."
    )
    principal_axis_offset_deg: Vec3
    notes: list[str]
    initial_attitude: InitialAttitudeCheck | None = None


# -- map -------------------------------------------------------------------------------------


class MapCurve(BaseModel):
    name: str
    label: str
    points: list[Pair]


class MapRegion(BaseModel):
    name: RegionName
    label: str
    stable_with_damping: bool
    polygon: list[Pair]


BindingName = Literal["k_pitch", "k_yaw", "minus_k_roll", "roll_yaw_oscillatory"]


class MapArea(BaseModel):
    """One area of the map in which the same modes fail (a stable region: none)."""

    name: str = Field(description="Stable per area: lagrange, debra_delp, pitch_upper, ….")
    region: RegionName
    failing_modes: list[ModeName]
    label: str
    label_at: Pair = Field(description="A point inside the area to put its label.")
    polygon: list[Pair]


class MapCondition(BaseModel):
    """A stability condition that can bind the margin (analyze's samples.binding)."""

    name: BindingName
    label: str


class StabilityMapResponse(BaseModel):
    x_axis: Literal["k_roll"]
    y_axis: Literal["k_yaw"]
    limits: Pair
    boundaries: list[MapCurve]
    regions: list[MapRegion]
    areas: list[MapArea] = Field(
        description="Every area of the square (stable regions and unstable areas by the "
        "modes that fail), with a label and a point to put it; together they tile it.")
    conditions: list[MapCondition] = Field(
        description="The conditions whose smallest sets the margin, with their statements.")


# -- mass properties -------------------------------------------------------------------------


class MassPropertiesRequest(_In):
    components: list[Component] = Field(min_length=1, max_length=5000)


class MassPropertiesResponse(BaseModel):
    mass_kg: float
    cg_m: Vec3
    inertia_kg_m2: Tensor = Field(description="About the CG, structure axes.")
    principal_moments_kg_m2: Vec3
    principal_axes: Tensor = Field(
        description="Row k: the principal axis assigned to structure axis k (x, y, z)."
    )
    principal_axis_offset_deg: Vec3


# -- analysis --------------------------------------------------------------------------------


class AnalyzeRequest(_In):
    plan: Plan
    samples_per_step: Annotated[int, Field(ge=2, le=1000)] = 50


class VerdictOut(BaseModel):
    criterion: str
    title: str
    status: StatusName
    value: float
    limit: float
    unit: str
    step_index: int = Field(description="Step of the worst instant; -1 is the structure at t=0.")
    t_s: float
    explanation: str


class StepSummary(BaseModel):
    index: int
    name: str
    t_start_s: float
    t_end_s: float
    duration_s: float
    share_stable: float
    min_margin: float
    worst_t_s: float
    region_end: RegionName
    k_roll_end: float
    k_pitch_end: float
    k_yaw_end: float
    mass_end_kg: float


class OrbitOut(BaseModel):
    altitude_km: float
    rate_rad_s: float
    period_s: float


class Samples(BaseModel):
    """Column arrays, one entry per sampled instant (index i of every column is instant i)."""

    t_s: list[float]
    step_index: list[int]
    mass_kg: list[float]
    cg_m: list[Vec3]
    base_offset_m: list[Vec3]
    base_velocity_m_s: list[Vec3]
    inertia_kg_m2: list[Tensor]
    principal_moments_kg_m2: list[Vec3]
    principal_axis_offset_deg: list[Vec3]
    k_roll: list[float]
    k_pitch: list[float]
    k_yaw: list[float]
    region: list[RegionName]
    failing_modes: list[list[ModeName]]
    margin: list[float]
    binding: list[BindingName] = Field(
        description="The condition that sets the margin at each instant (the stability-map's "
        "conditions name them).")
    status: list[StatusName] = Field(
        description="Pass / warn / fail of each instant by the MOIR criterion's rule."
    )
    relative_momentum_kg_m2_s: list[Vec3]


RowStatusName = Literal["pass", "warn", "fail", "not_judged"]


class VerdictRow(BaseModel):
    """One row of the verdict table (orbitwright.assess.verdict_table; docs/criteria.md)."""

    id: str
    row: int = Field(description="Row of the paper's Table 2 (the warnings: the row they "
                     "qualify).")
    title: str
    status: RowStatusName
    value: float | None
    limit: float | None
    unit: str
    worst_step: int | None = Field(description="-1 is the structure at t = 0.")
    worst_t_s: float | None
    evidence: Literal["static", "simulated", "both", "none"]
    why: str
    cite: str


class AnalyzeResponse(BaseModel):
    plan_name: str
    orbit: OrbitOut
    t_end_s: float
    share_stable: float
    boundary_band: float
    samples: Samples
    steps: list[StepSummary]
    verdicts: list[VerdictOut]
    verdict_table: list[VerdictRow] = Field(
        description="One row per row of Table 2; the dynamic rows are not_judged until an "
        "assessment of this plan version exists (POST /api/v1/assess).")
    verdict: RowStatusName = Field(description="The plan's combined verdict.")
    judged: bool = Field(description="Whether an assessment of this plan (by content hash) "
                         "judged the table.")
    plan_hash: str


# -- presets ---------------------------------------------------------------------------------


class PresetOut(BaseModel):
    name: str
    title: str
    summary: str
    steps: int


# -- simulation ------------------------------------------------------------------------------


class PerturbationIn(_In):
    """A small seeded offset of the initial state, so that unstable modes show."""

    angle_deg: Annotated[float, Field(ge=0.0, le=10.0, allow_inf_nan=False)] = Field(
        0.01, description="Size of the attitude offset, deg, along a direction drawn on the "
        "unit sphere.")
    rate_deg_s: Annotated[float, Field(ge=0.0, le=0.1, allow_inf_nan=False)] = Field(
        1e-5, description="Size of the body-rate offset, deg/s, along a second drawn "
        "direction.")
    seed: Annotated[int, Field(ge=0, le=2**32 - 1)] = Field(
        0, description="Seed of the draw (numpy default_rng): the same seed, the same run.")


class SimulationOptions(_In):
    """How to simulate a plan."""

    model: Literal["rigid", "kinematic", "dynamic"] = Field(
        "kinematic",
        description="rigid: the structure frozen as it is at t = 0; kinematic: the plan's "
        "steps drive I(t) and h(t) (paper eqs. 18-22); dynamic: components with a joint hang "
        "on compliant joints (springs and dampers, paper §III.E) with gravity gradient on "
        "every body; moves along a joint axis and rotations about a hinge drive the joints' "
        "setpoints (a locked coordinate follows its drive exactly: a prescribed motion), "
        "an extend deploys a rod on a joint; other motions are refused.",
    )
    torques: list[str] = Field(["gravity_gradient"], max_length=10,
                               description="External torques: gravity_gradient, "
                               "solar_pressure, aerodynamic, magnetic_residual (all but the "
                               "first need the plan's environment); [] is torque-free.")
    control: MagneticControl | None = Field(
        None, description="Magnetic control law (the plan's MagneticControl model). Which "
        "wins: options.control when given; else the plan's environment.control; with "
        "neither the run is uncontrolled. Its torque is the result's torque_control_n_m, the "
        "dipole it commanded control_dipole_a_m2.")
    t_end_s: Annotated[float, Field(gt=0.0, allow_inf_nan=False)] | None = Field(
        None, description="End time, s (default: end of the last step plus two orbits)."
    )
    sample_s: Annotated[float, Field(gt=0.0, allow_inf_nan=False)] | None = Field(
        None, description="Output spacing, s (default: one hundredth of an orbit)."
    )
    kernel: Literal["mujoco", "kane"] = Field(
        "mujoco",
        description="dynamic model only: what evaluates the equations of motion — MuJoCo "
        "(compiled, the default) or Orbitwright's own Kane's-method kernel in numpy (about ten "
        "times slower; the two agree to rounding, run both to check a result).",
    )
    perturbation: PerturbationIn | None = Field(
        None, description="Offset of the plan's initial attitude and rate (none: the plan's "
        "initial state exactly; from an exact equilibrium an unstable roll/yaw mode never "
        "grows). The state as run is in the result's initial_angles_deg / "
        "initial_rates_deg_s.")


class SimulateRequest(_In):
    plan: Plan
    options: SimulationOptions = Field(default_factory=SimulationOptions)


class Integrator(BaseModel):
    method: str
    rtol: float
    atol: float
    rhs_evaluations: int
    kernel: str | None = Field(None, description="dynamic model: the kernel that evaluated "
                               "the equations of motion (mujoco or kane); null otherwise")


class SimulationColumns(BaseModel):
    """Equal-length columns; vectors are [x, y, z] per sample, tensors 3×3 per sample."""

    model_config = ConfigDict(extra="allow")

    t_s: list[float]
    t_orbits: list[float]
    step_index: list[int]
    roll_deg: list[float]
    pitch_deg: list[float]
    yaw_deg: list[float]
    rate_x_deg_s: list[float]
    rate_y_deg_s: list[float]
    rate_z_deg_s: list[float]
    inertia_kg_m2: list[Tensor]
    principal_axis_offset_deg: list[Vec3]
    relative_momentum_kg_m2_s: list[Vec3]
    total_momentum_body_kg_m2_s: list[Vec3]
    total_momentum_magnitude_kg_m2_s: list[float]
    jacobi_kg_m2_s2: list[float | None] = Field(
        description="Jacobi integral where defined (rigid, conservative torques), else null."
    )
    base_offset_m: list[Vec3]


class SimulationDocument(BaseModel):
    model: str
    torques: list[str]
    perturbation: PerturbationIn | None = Field(
        description="The perturbation of the initial state as run (null: none).")
    control: MagneticControl | None = Field(
        None, description="The control law as run: options.control, else the plan's "
        "environment.control (null: none).")
    initial_angles_deg: list[float] = Field(
        description="Initial roll, pitch, yaw as run (the plan's plus the perturbation), deg.")
    initial_rates_deg_s: list[float] = Field(
        description="Initial relative body rates as run, deg/s.")
    t_end_s: float
    sample_s: float
    orbit_period_s: float
    integrator: Integrator
    verdicts: list[VerdictOut] = Field(
        description="Dynamic rows of Table 2 judged on the simulated history."
    )
    result: SimulationColumns


class SimulationCheck(BaseModel):
    """A simulation request that POST /api/v1/simulate would accept (a refusal is a 422)."""

    ok: Literal[True] = True
    model: str
    t_end_s: float = Field(description="End time, s (the default filled in).")
    sample_s: float = Field(description="Output spacing, s (the default filled in).")
    samples: int = Field(description="Output samples of the run.")
    orbit_period_s: float
    components: int = Field(description="Most components present at once.")
    bodies: int = Field(description="Dynamic model: most bodies at once (1 otherwise).")
    rate_steps: int = Field(description="Integration steps the initial tumble implies.")
    joint_steps: int | None = Field(
        None, description="Dynamic model: integration steps the joint stiffness implies over "
        "the run; null for the other models.")


class JobState(BaseModel):
    """The record of a job on the cluster (jobs.Job)."""

    id: str
    status: Literal["queued", "running", "done", "failed", "cancelled"]
    progress: float
    error: str | None
    submitted: float
    started: float | None
    finished: float | None


class SimulationJob(JobState):
    result: SimulationDocument | None


# -- assessment ------------------------------------------------------------------------------


class AssessRequest(_In):
    plan: Plan


class AssessSimulation(BaseModel):
    model: str
    t_end_s: float
    sample_s: float
    perturbation: dict[str, float] | None
    initial_angles_deg: Vec3
    initial_rates_deg_s: Vec3
    peak_excursion_deg: float
    rows: list[str] = Field(description="Ids of the rows this run judges.")


class Assessment(BaseModel):
    plan_hash: str
    verdict: RowStatusName
    verdicts: list[VerdictRow]
    simulation: AssessSimulation = Field(description="The kinematic model's run.")
    dynamic: AssessSimulation | None = Field(
        description="The dynamic model's run, for a plan whose parts hang on compliant joints "
        "(rows 4-6 and 8 read it: the springs and dampers simulated); null otherwise.")
    unsimulated: str | None = Field(
        description="Why a plan with compliant joints has no dynamic run (those rows are then "
        "not yet judged); null otherwise.")


class AssessJob(JobState):
    plan_hash: str
    result: Assessment | None
