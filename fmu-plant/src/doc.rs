//! The model part of `documentation/index.html`.

/// What the model is and what it computes; the variable table follows it on the page.
pub const HTML: &str = r#"
<h2>The model</h2>
<p>Two planar two-link arms in the horizontal plane (gravity along &minus;z) with their bases at
(+d2/2, 0) (arm 1, joints 1 and 2) and (&minus;d2/2, 0) (arm 2, joints 3 and 4). While the
<code>grasp</code> input is true the tips squeeze a rectangular load of width d1 and carry it by
friction; before that the load rests at (<code>load.x0</code>, <code>load.y0</code>).</p>

<h3>Arm dynamics (paper Eqs. 3&ndash;6)</h3>
<pre>M(q) q'' + c(q, q') + b q' = u + w + J(q)<sup>T</sup> f
M = [A1 + A2 + 2 A3 cos q2,  A2 + A3 cos q2;  A2 + A3 cos q2,  A2]
c = [&minus;A3 sin q2 (q2'<sup>2</sup> + 2 q1' q2'),  A3 sin q2 q1'<sup>2</sup>]
A1 = m1 k1<sup>2</sup> + m2 L1<sup>2</sup> + I1,  A2 = m2 k2<sup>2</sup> + I2,  A3 = m2 L1 k2   (arm 2: A4..A6 with links 3, 4)</pre>
<p>f is the force of the load on the tip: (+F1, &minus;Fs_y) on arm 1, (&minus;F2, &minus;Fs_y) on arm 2.</p>

<h3>Grasp and contact forces (Eqs. 7&ndash;16)</h3>
<p>The load centre is the mean of the two estimates of Eqs. (7)&ndash;(8): tip 1 minus d1/2 and tip 2
plus d1/2 along x. The load acceleration a used by the forces is the mean of the two tips'
accelerations passed through a first-order filter, <code>load.T_f</code> da/dt + a = a<sub>tips</sub>
(a continuous state, reset to 0 when the grasp closes). This keeps the model well posed: solving a and
the arm accelerations together has no solution for some plausible states.</p>
<pre>Fs_y = m a_y / 2
S    = sqrt((m a_y / 2)<sup>2</sup> + (m g / 2)<sup>2</sup>) / mu
a_x &ge; 0:  F1 = S,          F2 = S + m a_x     (Eqs. 13, 14)
a_x &lt; 0:  F1 = S &minus; m a_x,  F2 = S           (Eqs. 15, 16)</pre>
<p>At rest F1 = F2 = m g / (2 mu). The load mass is <code>load.m0</code> before
<code>load.t_mass</code> and <code>load.m1</code> from then on.</p>

<h3>Disturbances</h3>
<p>w = w<sub>noise</sub> + <code>w_ext</code>. w<sub>noise</sub> is zero-mean Gaussian with standard
deviation <code>noise.sigma</code> per joint, held over <code>noise.period</code>. Sample k is a pure
function of (<code>noise.seed</code>, k) (ChaCha8 with stream k): the sequence is the same for any
communication step, after any restore, on any platform, to the last bit: the Box-Muller
transform of two uniforms per pair of joints, with <code>log</code> and <code>sincos</code> compiled
into the FMU (the libm crate), none from the host's C library. The output <code>w[i]</code> is the value in effect at the output
time.</p>

<h3>Numerics and co-simulation</h3>
<ul>
<li>Fixed-step RK4 over the ten states (q, q', a), with steps of at most <code>solver.h_max</code>.
Every step is divided at the time events (each disturbance sample boundary, the mass step) and lands
exactly on t + h, so the result does not depend on where the communication points are: to
rounding when they lie on the internal grid (for example any multiple of <code>solver.h_max</code>),
and to about 1e-6 relative otherwise, because the force law switches branch at a_x = 0 (a kink that a
fixed-step integrator does not locate).</li>
<li>Inputs are held over a communication step; <code>grasp</code> is sampled at its start.</li>
<li>Outputs change only in fmi2DoStep: after fmi2DoStep(t, h) they are the values at t + h, and no
output has direct feedthrough (<code>dependencies=""</code>).</li>
<li>Parameters are checked at fmi2ExitInitializationMode: masses, k, b, d1, g and load masses must be
&ge; 0; inertias, lengths, mu, <code>load.T_f</code>, <code>noise.period</code> and
<code>solver.h_max</code> must be &gt; 0. A refused value is named in the log and the instance stays
in initialization mode.</li>
<li>If the state would become non-finite (for example under absurd torques), fmi2DoStep returns
fmi2Discard with the state kept at the last good time, which fmi2GetRealStatus(fmi2LastSuccessfulTime)
reports.</li>
<li>One fmi2DoStep takes at most a million internal RK4 steps (a fraction of a second): a
communication step that <code>solver.h_max</code> or <code>noise.period</code> would make longer is
refused at once with fmi2Discard, naming both, and the state unchanged.</li>
<li>FMU state: get/set and serialization are supported; a restored state continues bit for bit.</li>
</ul>
"#;
