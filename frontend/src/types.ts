// The plan document and the API's answers, as the backend defines them
// (backend/src/orbitwright/plan/schema.py, api/schemas.py). Degrees and km at this boundary.

export type Vec3 = [number, number, number];
export type AxisName = "x" | "y" | "z" | "-x" | "-y" | "-z";
export type Axis = AxisName | Vec3;

export interface Orbit {
  altitude_km: number;
  inclination_deg?: number;
}

export interface InitialAttitude {
  angles_deg: Vec3;
  rates_deg_s: Vec3;
}

/** Spring constants of a joint's slide and three hinges; null locks a coordinate (rigid). */
export type JointStiffnessValue = number | null;
export interface JointStiffness {
  translation_n_m: JointStiffnessValue;
  rotation_n_m_rad: [JointStiffnessValue, JointStiffnessValue, JointStiffnessValue];
}
/** Damper constants (≥ 0); the backend defaults missing ones to 0. */
export interface JointDamping {
  translation_n_s_m?: number;
  rotation_n_m_s_rad?: Vec3;
}
/** A compliant joint to the parent (the dynamic model; plan/schema.py class Joint). */
export interface Joint {
  parent: string;
  anchor_m: Vec3;
  axis: Axis;
  stiffness: JointStiffness;
  damping?: JointDamping;
}

interface ComponentBase {
  id: string;
  mass_kg: number;
  label?: string | null;
  joint?: Joint | null;
}
export interface PointComponent extends ComponentBase { shape: "point"; position_m: Vec3 }
export interface RodComponent extends ComponentBase { shape: "rod"; start_m: Vec3; end_m: Vec3 }
export interface BoxComponent extends ComponentBase {
  shape: "box"; position_m: Vec3; size_m: Vec3; rotation_deg?: Vec3;
}
export interface PlateComponent extends ComponentBase {
  shape: "plate"; position_m: Vec3; size_m: [number, number]; normal?: Axis; rotation_deg?: Vec3;
}
export interface InertiaComponent extends ComponentBase {
  shape: "inertia"; position_m: Vec3; inertia_kg_m2: [Vec3, Vec3, Vec3];
}
export type Component =
  | PointComponent | RodComponent | BoxComponent | PlateComponent | InertiaComponent;
export type Shape = Component["shape"];

export interface AddAction { kind: "add"; component: Component }
export interface RemoveAction { kind: "remove"; component_id: string }
export interface MoveAction { kind: "move"; component_id: string; path_m: Vec3[]; speed_m_s: number }
export interface ExtendAction {
  kind: "extend"; component_id: string; to_length_m: number; speed_m_s: number;
}
export interface RotateAction {
  kind: "rotate"; component_id: string; axis: Axis; pivot_m: Vec3; angle_deg: number;
  rate_deg_s: number;
}
export interface WaitAction { kind: "wait"; duration_s: number }
export type Action =
  | AddAction | RemoveAction | MoveAction | ExtendAction | RotateAction | WaitAction;
export type ActionKind = Action["kind"];

export interface Step { name: string; actions: Action[] }

export interface Plan {
  schema_version?: 1;
  name: string;
  description?: string;
  orbit: Orbit;
  initial_attitude?: InitialAttitude;
  components: Component[];
  steps: Step[];
}

// -- answers -------------------------------------------------------------------------------

export type RegionName = "lagrange" | "debra_delp" | "unstable";
export type Status = "pass" | "warn" | "fail";

export interface Verdict {
  criterion: string;
  title: string;
  status: Status;
  value: number;
  limit: number;
  unit: string;
  step_index: number;
  t_s: number;
  explanation: string;
}

export interface StepSummary {
  index: number;
  name: string;
  t_start_s: number;
  t_end_s: number;
  duration_s: number;
  share_stable: number;
  min_margin: number;
  worst_t_s: number;
  region_end: RegionName;
  k_roll_end: number;
  k_pitch_end: number;
  k_yaw_end: number;
  mass_end_kg: number;
}

export interface Samples {
  t_s: number[];
  step_index: number[];
  mass_kg: number[];
  k_roll: number[];
  k_pitch: number[];
  k_yaw: number[];
  region: RegionName[];
  failing_modes: string[][];
  margin: number[];
  status: Status[]; // the API's pass / warn / fail of each instant
  principal_axis_offset_deg: Vec3[];
}

export interface Analysis {
  plan_name: string;
  orbit: { altitude_km: number; rate_rad_s: number; period_s: number };
  t_end_s: number;
  share_stable: number;
  boundary_band: number;
  samples: Samples;
  steps: StepSummary[];
  verdicts: Verdict[];
}

export interface MapCurve { name: string; label: string; points: [number, number][] }
export interface MapRegion {
  name: RegionName; label: string; stable_with_damping: boolean; polygon: [number, number][];
}
export interface StabilityMap {
  x_axis: "k_roll"; y_axis: "k_yaw"; limits: [number, number];
  boundaries: MapCurve[]; regions: MapRegion[];
}

export interface PresetInfo { name: string; title: string; summary: string; steps: number }

export interface StoredPlan { id: string; version: number; plan: Plan }
export interface StoredPlanInfo { id: string; version: number; name: string; updated?: string }

export interface ViewerInfo {
  host: string; requested_port: number; port: number; views: number; idle_timeout_s: number;
}
export interface ViewOut {
  id: string; port: number; clients: number; plan_name: string; step_index: number;
  step_name: string; tau_s: number | null; t_s: number | null; instants: number; parts: number;
  moving: number; k_roll: number | null; k_pitch: number | null; k_yaw: number | null; region: string;
  attitude: boolean;
}

export type SimStatus = "queued" | "running" | "done" | "failed" | "cancelled";
export interface SimulationDocument {
  model: string;
  torques: string[];
  t_end_s: number;
  sample_s: number;
  orbit_period_s: number;
  integrator: {
    method: string;
    rtol: number;
    atol: number;
    rhs_evaluations: number;
    kernel: string | null;
  };
  result: Record<string, unknown> & {
    t_s: number[]; t_orbits: number[]; step_index: number[];
    roll_deg: number[]; pitch_deg: number[]; yaw_deg: number[];
    rate_x_deg_s: number[]; rate_y_deg_s: number[]; rate_z_deg_s: number[];
    inertia_kg_m2: [Vec3, Vec3, Vec3][]; principal_axis_offset_deg: Vec3[];
  };
}
export interface SimulationJob {
  id: string; status: SimStatus; progress: number; error: string | null;
  result: SimulationDocument | null;
}
export type SimulationModel = "rigid" | "kinematic" | "dynamic";
export type SimulationKernel = "mujoco" | "kane";
/** POST /api/v1/simulations/check: what a run of an accepted request would be. */
export interface SimulationCheck {
  ok: true;
  model: string;
  t_end_s: number;
  sample_s: number;
  samples: number;
  orbit_period_s: number;
  components: number;
  bodies: number;
  rate_steps: number;
  /** dynamic model only (null otherwise) */
  joint_steps: number | null;
}

export interface SimulationOptions {
  model: SimulationModel;
  torques: string[];
  t_end_s?: number | null;
  sample_s?: number | null;
  /** dynamic model only */
  kernel?: SimulationKernel;
}
