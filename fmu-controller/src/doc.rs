//! The model part of `documentation/index.html`.

/// What the model is and what it computes; the variable table follows it on the page.
pub const HTML: &str = r#"
<h2>The model</h2>
<p>The trajectory planner and the joint controllers of the dual-arm robot: a discrete controller
that reads the measured joint angles <code>theta</code> and rates <code>omega</code> of the plant and
returns the joint torques <code>u</code> and the <code>grasp</code> signal. Arm 1 (joints 1, 2) has its
base at (+d2/2, 0), arm 2 (joints 3, 4) at (&minus;d2/2, 0). The controller uses its own nominal arm
model (<code>m</code>, <code>I</code>, <code>L</code>, <code>k</code>, <code>d1</code>,
<code>d2</code>, same names, units and defaults as the plant's), which may differ from the plant's
true parameters to study robustness to model error.</p>

<h3>Reference trajectory (paper Eqs. 40&ndash;45)</h3>
<pre>s(t)   = exp(&minus;50 t<sup>3</sup>)           (s = 1 for t &lt; 0: the path holds its initial point)
s'(t)  = &minus;150 t<sup>2</sup> s
s''(t) = (22500 t<sup>4</sup> &minus; 300 t) s
p(t)   = p<sub>f</sub> + (p<sub>i</sub> &minus; p<sub>f</sub>) s,   p' = (p<sub>i</sub> &minus; p<sub>f</sub>) s',   p'' = (p<sub>i</sub> &minus; p<sub>f</sub>) s''</pre>
<ul>
<li>Approach, t &lt; <code>t_grasp</code>: tip 1 from (<code>tip1.xi</code>, <code>tip1.yi</code>) to
(<code>tip1.xf</code>, <code>tip1.yf</code>) and tip 2 likewise, blended with s(t); the load reference
stays at (<code>load.xi</code>, <code>load.yi</code>).</li>
<li>Transport, t &ge; <code>t_grasp</code>: the load centre from (<code>load.xi</code>,
<code>load.yi</code>) to (<code>load.xf</code>, <code>load.yf</code>) with s(t &minus; t_grasp); tip 1
at load + d1/2, tip 2 at load &minus; d1/2 along x, same y. The output <code>grasp</code> is true from
then on. A time within 10<sup>&minus;9</sup> (relative) of t_grasp counts as t_grasp, so a time summed
from communication steps does not miss it by rounding. If the approach does not end where the
transport begins, the reference jumps at t_grasp and initialization logs a warning.</li>
<li>Joint reference: inverse kinematics of the nominal arms on the elbow branches
&theta;2 &gt; 0 (arm 1) and &theta;4 &lt; 0 (arm 2), each angle within &pi; of the previous reference
(at the first sample: of the measured angles, whose start values are the paper's initial angles
(0, &pi;/2, &pi;, &minus;&pi;/2)), so the reference is continuous and arm 2's shoulder stays near &pi;.
Then <code>omega_ref</code> = J<sup>&minus;1</sup> x' and <code>alpha_ref</code> =
J<sup>&minus;1</sup> (x'' &minus; J' q'<sub>ref</sub>) with the analytic x', x''.</li>
<li>A target out of the nominal arm's reach, or one reachable only where |det J| &le;
10<sup>&minus;6</sup> L<sub>a</sub> L<sub>b</sub> (arm stretched or folded), makes fmi2DoStep return
fmi2Discard with a message naming the time and the target (category logStatusDiscard). The
controller keeps its state and outputs of the last good time, which
fmi2GetRealStatus(fmi2LastSuccessfulTime) reports; no NaN ever reaches an output. The same holds if
the law would produce a non-finite torque.</li>
</ul>

<h3>Control laws (parameter <code>law</code>, type ControlLaw)</h3>
<p>Sampled at the communication points t<sub>k</sub> with step h<sub>k</sub> = t<sub>k</sub> &minus;
t<sub>k&minus;1</sub> (the step the master passes; variable steps are fine):</p>
<pre>e<sub>k</sub> = theta_ref(t<sub>k</sub>) &minus; theta<sub>k</sub>,   e'<sub>k</sub> = omega_ref(t<sub>k</sub>) &minus; omega<sub>k</sub>,   sigma<sub>k</sub> = lambda e<sub>k</sub> + e'<sub>k</sub>       (Eq. 22)
I<sub>k</sub>    = I<sub>k&minus;1</sub> + e<sub>k</sub> h<sub>k</sub>
uhat<sub>k</sub> = uhat<sub>k&minus;1</sub> + alpha<sub>k</sub> (u<sub>k&minus;1</sub> &minus; uhat<sub>k&minus;1</sub>),   alpha<sub>k</sub> = 1 &minus; exp(&minus;h<sub>k</sub> / tau)   (Eq. 35, exact for u held over the step)

PID      (1, Eq. 37):  u<sub>k</sub> = Kp (e<sub>k</sub> + tau_d e'<sub>k</sub> + I<sub>k</sub> / tau_i)
SMC      (2, Eq. 36):  u<sub>k</sub> = uhat<sub>k</sub> + M<sub>nom</sub>(theta<sub>k</sub>) Gamma sigma<sub>k</sub>
SMC_sign (3, Eq. 39):  u<sub>k</sub> = uhat<sub>k</sub> + M<sub>nom</sub>(theta<sub>k</sub>) Gamma sign(sigma<sub>k</sub>)</pre>
<p>M<sub>nom</sub> is the 2&times;2 mass matrix of each nominal arm at the measured angles, applied to
the vector (Gamma<sub>a</sub> sigma<sub>a</sub>, Gamma<sub>b</sub> sigma<sub>b</sub>) of that arm's two
joints. sign(0) = 0. The default law is SMC.</p>
<ul>
<li><b>Gamma.</b> The paper uses Gamma = 1000 for SMC (the start value) and Gamma = 70 for SMC_sign:
a scenario that selects SMC_sign must set <code>Gamma[j]</code> = 70 to match the paper. Gamma is
declared without a unit because it is a rate (1/s) in SMC and an acceleration (rad/s2) in
SMC_sign.</li>
<li><b>Initial sample</b> (k = 0, at the start time, in initialization mode): the integral starts at
I<sub>0</sub> = 0 and uhat<sub>0</sub> = 0, with u<sub>&minus;1</sub> = 0; the first updates happen at
the first step. So u<sub>0</sub> = Kp (e<sub>0</sub> + tau_d e'<sub>0</sub>) for PID and
u<sub>0</sub> = M<sub>nom</sub> Gamma sigma<sub>0</sub> (or sign(sigma<sub>0</sub>)) for the SMCs,
which is zero when the plant starts on the reference.</li>
<li><b>Discrete state under every law.</b> The integral and the estimate uhat (output
<code>u_eq</code>) are updated at every sample whatever the law, uhat tracking the torque actually
applied. Switching <code>law</code> between steps is therefore bumpless for the SMCs: uhat already
holds the torque in use.</li>
<li><b>Figures of merit</b> (Tables 1&ndash;2): each step adds e<sub>k</sub><sup>2</sup>
h<sub>k</sub> to <code>ise_e[j]</code> and u<sub>k</sub><sup>2</sup> h<sub>k</sub> to
<code>ise_u[j]</code>, with the values computed at its end t<sub>k</sub>; <code>e_max[j]</code> is the
largest |e<sub>k</sub>| over the same samples. All three are 0 at the start time, so a master reads
the paper's tables at the end of the run.</li>
</ul>

<h3>Sampling in a co-simulation</h3>
<ul>
<li>fmi2DoStep(t, h) takes the inputs as the measurements at t + h, computes the sample k at t + h
and publishes u for t + h. The outputs thus change only in fmi2DoStep and have no direct
feedthrough (<code>dependencies=""</code>). A Gauss&ndash;Seidel master that steps the plant to t + h,
passes its theta and omega, then steps the controller over the same interval applies each torque
with no delay beyond the zero-order hold; a Jacobi master (inputs from t) adds one step of delay.</li>
<li>The initial torques are computed in initialization mode from the inputs set there: getting
<code>u</code> after setting <code>theta</code>/<code>omega</code> recomputes them (ModelStructure
lists u, theta_ref, e and sigma as initial unknowns depending on the inputs).</li>
<li>The tip references (<code>tip1_ref.x</code> &hellip;) and the load reference are outputs too, for
plotting the planned paths against the plant's tips.</li>
</ul>

<h3>Parameters</h3>
<ul>
<li><b>Tunable:</b> <code>law</code> and every gain (<code>Kp</code>, <code>tau_i</code>,
<code>tau_d</code>, <code>lambda</code>, <code>Gamma</code>, <code>tau</code>) may be changed between
steps; the change takes effect at the next step (alpha is recomputed from the new tau). The nominal
model, the trajectory points and <code>t_grasp</code> are fixed.</li>
<li><b>Checked at fmi2ExitInitializationMode</b> (and for tunable changes, which are refused as a
whole if invalid): tau_i, tau, inertias and lengths &gt; 0; Kp, tau_d, lambda, Gamma, masses, k and
d1 &ge; 0; the initial and final points of both tip paths, and the tip positions of the initial and
final load points, must be reachable by the nominal arms away from their singular poses. A refused
value is named in the log with its value and the instance stays in initialization mode.</li>
<li>FMU state: get/set and serialization are supported; a restored state continues bit for bit.</li>
</ul>
"#;
