// deckland replay viewer (three.js r111 from Debian's libjs-three). `deckland replay`
// inlines this file, three.js, OrbitControls and the run's data into one HTML page.
//
// World frame W is ENU with z up and z = 0 the undisturbed sea (as in deckland). The sea
// is eq. 27-28 of the paper in the forward (displaced-grid) form: every grid vertex is an
// undisturbed point x0, drawn at x0 - r sum q_i d_i A_i sin(theta_i), zeta = r sum A_i
// cos(theta_i), theta_i = k_i d_i . x0 - w_i t + phi_i, with the run's own components
// (run.json "waves": the components the world used, not re-derived here).
//
// The green line is the MPC's planned horizon (plan.csv) of the last planner cycle at or
// before the shown time: 20 samples 0.1 s apart, sample 0 the MPC's initial state.
//
// URL hash options: #t=<seconds|touchdown|end>&cam=<uav|deck|orbit>&speed=<x>&play=1,
// and #selftest (the headless-browser test: see tools/test/viz_test.py).
(function () {
  'use strict';

  var D = JSON.parse(document.getElementById('deckland-data').textContent);
  var RUN = D.run, TR = D.trace, SEA = D.sea, BOAT = D.boat, UAVG = D.uav, HOR = D.horizon;
  var DEG = Math.PI / 180;

  // ------------------------------------------------------------------ options
  var opts = {};
  (location.hash || '').replace(/^#/, '').split('&').forEach(function (kv) {
    if (!kv) return;
    var p = kv.split('=');
    opts[decodeURIComponent(p[0])] = p.length > 1 ? decodeURIComponent(p[1]) : '1';
  });
  var selftest = 'selftest' in opts;

  // ------------------------------------------------------------------ trace
  function floats(a) {
    var out = new Float64Array(a.length);
    for (var i = 0; i < a.length; ++i) out[i] = (a[i] === null) ? NaN : a[i];
    return out;
  }
  var T = floats(TR.t), N = T.length;
  var UAV = floats(TR.uav), DECK = floats(TR.deck), REF = floats(TR.ref);
  var PLAN_T = floats(HOR.t), PLAN = floats(HOR.xyz), NPLAN = PLAN_T.length;
  var t0 = T[0], tEnd = T[N - 1];
  var tContact = (typeof RUN.first_contact_time_s === 'number') ? RUN.first_contact_time_s : NaN;

  function indexAt(t) {  // last row with T[i] <= t
    var lo = 0, hi = N - 1;
    if (t <= T[0]) return 0;
    if (t >= T[hi]) return hi;
    while (hi - lo > 1) {
      var mid = (lo + hi) >> 1;
      if (T[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }
  function wrapDeg(a) { return a - 360 * Math.round(a / 360); }
  // Pose [x, y, z, roll, pitch, yaw] (m, rad) interpolated at t.
  function poseAt(arr, t, out) {
    var i = indexAt(t), j = Math.min(i + 1, N - 1);
    var f = (j > i) ? Math.min(1, Math.max(0, (t - T[i]) / (T[j] - T[i]))) : 0;
    for (var k = 0; k < 3; ++k) out[k] = arr[6 * i + k] + f * (arr[6 * j + k] - arr[6 * i + k]);
    for (k = 3; k < 6; ++k) {
      var a = arr[6 * i + k], b = arr[6 * j + k];
      out[k] = (a + f * wrapDeg(b - a)) * DEG;
    }
    return out;
  }

  // ------------------------------------------------------------------ sea
  var comps = SEA.components;
  function ramp(t) {
    if (!(SEA.ramp_s > 0)) return 1;
    var tr = t - (SEA.ramp_start_s || 0);
    if (!(tr > 0)) return 0;
    var u = tr / SEA.ramp_s;
    return u >= 1 ? 1 : u * u * u * (10 + u * (-15 + 6 * u));
  }
  // Elevation at the horizontal point p for a sea without steepness (x0 = p exactly).
  function elevationAt(x, y, t) {
    var z = 0;
    for (var c = 0; c < comps.length; ++c) {
      var k = comps[c];
      var th = k.wavenumber_radpm * (k.direction[0] * x + k.direction[1] * y) -
               k.omega_radps * t + k.phase_rad;
      z += k.amplitude_m * Math.cos(th);
    }
    return ramp(t) * z;
  }

  // ------------------------------------------------------------------ scene
  THREE.Object3D.DefaultUp.set(0, 0, 1);
  var view = document.getElementById('view');
  var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  view.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xa9c8e0);
  scene.fog = new THREE.Fog(0xa9c8e0, 60, 170);
  var camera = new THREE.PerspectiveCamera(50, window.innerWidth / window.innerHeight, 0.1, 600);
  scene.add(new THREE.HemisphereLight(0xe8f1ff, 0x1b3247, 0.75));
  var sun = new THREE.DirectionalLight(0xffffff, 0.8);
  sun.position.set(-40, -30, 60);
  scene.add(sun);

  // Sea: a square grid of undisturbed points around the deck, moved in whole cells.
  var SEA_SIZE = 200, SEA_SEG = 140, CELL = SEA_SIZE / SEA_SEG;
  var seaGeom = new THREE.PlaneBufferGeometry(SEA_SIZE, SEA_SIZE, SEA_SEG, SEA_SEG);
  var seaPos = seaGeom.attributes.position;
  var seaBase = Float32Array.from(seaPos.array);
  var seaMat = new THREE.MeshPhongMaterial({ color: 0x1f6189, specular: 0x8fb8d8, shininess: 40,
                                             transparent: true, opacity: 0.9,
                                             side: THREE.DoubleSide });
  var seaMesh = new THREE.Mesh(seaGeom, seaMat);
  scene.add(seaMesh);
  function updateSea(t, cx, cy) {
    var ox = Math.round(cx / CELL) * CELL, oy = Math.round(cy / CELL) * CELL;
    var r = ramp(t), a = seaPos.array;
    var nc = comps.length;
    for (var v = 0; v < a.length; v += 3) {
      var x0 = seaBase[v] + ox, y0 = seaBase[v + 1] + oy;
      var dx = 0, dy = 0, z = 0;
      for (var c = 0; c < nc; ++c) {
        var k = comps[c];
        var th = k.wavenumber_radpm * (k.direction[0] * x0 + k.direction[1] * y0) -
                 k.omega_radps * t + k.phase_rad;
        var s = Math.sin(th), co = Math.cos(th);
        var qa = k.steepness * k.amplitude_m * s;
        dx -= qa * k.direction[0];
        dy -= qa * k.direction[1];
        z += k.amplitude_m * co;
      }
      a[v] = x0 + r * dx; a[v + 1] = y0 + r * dy; a[v + 2] = r * z;
    }
    seaPos.needsUpdate = true;
    seaGeom.computeVertexNormals();
  }

  // Boat: the pad frame P is the trace's deck pose; the hull hangs below it.
  function padTexture() {
    // A power-of-two canvas stretched over the pad: draw in metres.
    var cv = document.createElement('canvas');
    cv.width = 512; cv.height = 256;
    var g = cv.getContext('2d');
    g.scale(cv.width / BOAT.pad_length_m, cv.height / BOAT.pad_width_m);
    g.translate(BOAT.pad_length_m / 2, BOAT.pad_width_m / 2);
    g.fillStyle = '#d9d9d9';
    g.fillRect(-BOAT.pad_length_m / 2, -BOAT.pad_width_m / 2, BOAT.pad_length_m, BOAT.pad_width_m);
    g.strokeStyle = '#f1c232'; g.lineWidth = 0.06;
    g.strokeRect(-BOAT.pad_length_m / 2 + 0.03, -BOAT.pad_width_m / 2 + 0.03,
                 BOAT.pad_length_m - 0.06, BOAT.pad_width_m - 0.06);
    // An AprilTag-like 1 m marker at the pad centre (pattern only).
    var s = 1.0, x = -s / 2, y = -s / 2, c = s / 8;
    g.fillStyle = '#000'; g.fillRect(x, y, s, s);
    g.fillStyle = '#fff'; g.fillRect(x + c, y + c, s - 2 * c, s - 2 * c);
    var bits = [1, 0, 1, 1, 0, 0, 1, 0, 1, 1, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1, 0, 0, 1, 1, 0,
                1, 0, 1, 1, 0, 1, 0, 0, 1, 1];
    g.fillStyle = '#000';
    for (var i = 0; i < 36; ++i) {
      if (bits[i]) g.fillRect(x + 2 * c + (i % 6) * c * 4 / 6, y + 2 * c + Math.floor(i / 6) * c * 4 / 6,
                              c * 4 / 6, c * 4 / 6);
    }
    var tex = new THREE.CanvasTexture(cv);
    tex.anisotropy = 4;
    return tex;
  }
  var boat = new THREE.Group();
  var hullMat = new THREE.MeshPhongMaterial({ color: 0x3c3c3c, shininess: 20 });
  var frameMat = new THREE.MeshPhongMaterial({ color: 0x9aa3ab, shininess: 30 });
  var padZ = -BOAT.pad_above_cog_m;  // CoG relative to the pad centre
  (function buildBoat() {
    var pz = BOAT.pontoon_z_b_m + padZ, L = BOAT.pontoon_length_m, R = BOAT.pontoon_radius_m;
    [-1, 1].forEach(function (side) {
      var g = new THREE.CylinderBufferGeometry(R, R, L, 20);
      g.rotateZ(Math.PI / 2);
      var m = new THREE.Mesh(g, hullMat);
      m.position.set(-BOAT.pad_x_b_m, side * BOAT.pontoon_y_m, pz);
      boat.add(m);
      var nose = new THREE.Mesh(new THREE.SphereBufferGeometry(R, 16, 10), hullMat);
      nose.scale.set(2.2, 1, 1);
      nose.position.set(-BOAT.pad_x_b_m + L / 2, side * BOAT.pontoon_y_m, pz);
      boat.add(nose);
      // Struts from the pontoons up to the deck.
      [-1.1, 1.1].forEach(function (x) {
        var h = -pz;
        var st = new THREE.Mesh(new THREE.BoxBufferGeometry(0.08, 0.08, h), frameMat);
        st.position.set(x, side * BOAT.pontoon_y_m * 0.85, pz + h / 2);
        st.rotation.x = -side * 0.35;
        boat.add(st);
      });
    });
    var pad = new THREE.Mesh(new THREE.BoxBufferGeometry(BOAT.pad_length_m, BOAT.pad_width_m, 0.05),
                             [frameMat, frameMat, frameMat, frameMat,
                              new THREE.MeshPhongMaterial({ map: padTexture(), shininess: 5 }),
                              frameMat]);
    pad.position.z = -0.025;
    boat.add(pad);
    var beam = new THREE.Mesh(new THREE.BoxBufferGeometry(0.12, 2 * BOAT.pontoon_y_m + 0.2, 0.1),
                              frameMat);
    beam.position.set(-L / 2 + 0.6, 0, pz + 0.55);
    boat.add(beam);
  })();
  scene.add(boat);

  // UAV: an X quadrotor of the run's arm length, front arms red, with its landing gear.
  var uav = new THREE.Group();
  (function buildUav() {
    var arm = UAVG.arm_length_m, bh = UAVG.body_height_m * 0.5;
    var body = new THREE.Mesh(new THREE.BoxBufferGeometry(0.22, 0.16, bh),
                              new THREE.MeshPhongMaterial({ color: 0x222831 }));
    uav.add(body);
    for (var i = 0; i < 4; ++i) {
      var ang = Math.PI / 4 + i * Math.PI / 2;
      var front = Math.cos(ang) > 0;
      var m = new THREE.Mesh(new THREE.BoxBufferGeometry(arm, 0.03, 0.02),
                             new THREE.MeshPhongMaterial({ color: front ? 0xd63c3c : 0x444c56 }));
      m.position.set(Math.cos(ang) * arm / 2, Math.sin(ang) * arm / 2, 0);
      m.rotation.z = ang;
      uav.add(m);
      var rotor = new THREE.Mesh(new THREE.CylinderBufferGeometry(0.19, 0.19, 0.01, 24),
                                 new THREE.MeshPhongMaterial({ color: 0xcfd8e3, transparent: true,
                                                               opacity: 0.55 }));
      rotor.rotation.x = Math.PI / 2;
      rotor.position.set(Math.cos(ang) * arm, Math.sin(ang) * arm, 0.04);
      uav.add(rotor);
    }
    var gh = UAVG.landing_gear_height_m, fs = UAVG.foot_half_span_m;
    var legMat = new THREE.MeshPhongMaterial({ color: 0x555555 });
    [-1, 1].forEach(function (sy) {
      var skid = new THREE.Mesh(new THREE.BoxBufferGeometry(2 * fs + 0.06, 0.02, 0.02), legMat);
      skid.position.set(0, sy * fs, -gh);
      uav.add(skid);
      [-1, 1].forEach(function (sx) {
        var leg = new THREE.Mesh(new THREE.BoxBufferGeometry(0.015, 0.015, gh), legMat);
        leg.position.set(sx * fs * 0.6, sy * fs, -gh / 2);
        uav.add(leg);
      });
    });
  })();
  uav.scale.setScalar(1.0);
  scene.add(uav);

  // Paths (all rows; the draw range grows with time).
  function pathLine(arr, stride, color) {
    var pts = new Float32Array(3 * N);
    for (var i = 0; i < N; ++i) {
      pts[3 * i] = arr[stride * i]; pts[3 * i + 1] = arr[stride * i + 1];
      pts[3 * i + 2] = arr[stride * i + 2];
    }
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pts, 3));
    var l = new THREE.Line(g, new THREE.LineBasicMaterial({ color: color }));
    l.frustumCulled = false;
    scene.add(l);
    return l;
  }
  var uavPath = pathLine(UAV, 6, 0xffd966);
  var deckPath = pathLine(DECK, 6, 0xff7b6b);

  // The planned horizon ahead of the UAV (plan.csv).
  var H = HOR.steps;
  var horGeom = new THREE.BufferGeometry();
  var horPts = new Float32Array(3 * H);
  horGeom.setAttribute('position', new THREE.BufferAttribute(horPts, 3));
  var horLine = new THREE.Line(horGeom, new THREE.LineBasicMaterial({ color: 0x2ee66b }));
  var horDots = new THREE.Points(horGeom, new THREE.PointsMaterial({ color: 0x2ee66b, size: 0.18 }));
  horLine.name = 'planned-horizon'; horDots.name = 'planned-horizon-samples';
  horLine.frustumCulled = false; horDots.frustumCulled = false;
  scene.add(horLine); scene.add(horDots);
  var horizonCount = 0, horizonPlan = -1;
  function planAt(t) {  // last plan with PLAN_T[p] <= t, or -1
    var lo = 0, hi = NPLAN - 1;
    if (NPLAN === 0 || t < PLAN_T[0]) return -1;
    if (t >= PLAN_T[hi]) return hi;
    while (hi - lo > 1) {
      var mid = (lo + hi) >> 1;
      if (PLAN_T[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }
  function updateHorizon(t) {
    var p = planAt(t), n = 0;
    // A plan older than its own horizon is stale (the planner stopped): draw none.
    if (p >= 0 && t - PLAN_T[p] <= H * HOR.step_s) {
      for (var s = 0; s < H; ++s) {
        var o = (p * H + s) * 3;
        var x = PLAN[o], y = PLAN[o + 1], z = PLAN[o + 2];
        if (!isFinite(x) || !isFinite(y) || !isFinite(z)) break;
        horPts[3 * n] = x; horPts[3 * n + 1] = y; horPts[3 * n + 2] = z; ++n;
      }
    }
    horGeom.attributes.position.needsUpdate = true;
    horGeom.setDrawRange(0, n);
    horizonCount = n;
    horizonPlan = n > 0 ? p : -1;
  }

  // Touchdown marker: a ring on the pad (child of the boat) where the UAV centre touched.
  var tdMarker = new THREE.Mesh(new THREE.TorusBufferGeometry(0.3, 0.035, 8, 40),
                                new THREE.MeshBasicMaterial({ color: 0xffd400 }));
  tdMarker.visible = false;
  boat.add(tdMarker);
  if (isFinite(tContact)) {
    var tu = poseAt(UAV, tContact, new Float64Array(6)), td = poseAt(DECK, tContact, new Float64Array(6));
    var rel = new THREE.Vector3(tu[0] - td[0], tu[1] - td[1], tu[2] - td[2]);
    var q = new THREE.Quaternion().setFromEuler(new THREE.Euler(td[3], td[4], td[5], 'ZYX'));
    rel.applyQuaternion(q.inverse());
    tdMarker.position.set(rel.x, rel.y, 0.01);
  }

  // ------------------------------------------------------------------ cameras
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  controls.enabled = false;
  var camMode = 'uav';
  var camSmooth = null;
  var lastDeck = null;
  var pu = new Float64Array(6), pd = new Float64Array(6);
  function setCamera(mode) {
    camMode = mode;
    controls.enabled = (mode === 'orbit');
    camSmooth = null;
    if (mode === 'orbit') {
      controls.target.set(pd[0], pd[1], pd[2] + 1);
      controls.update();
      lastDeck = [pd[0], pd[1], pd[2]];
    }
    document.getElementById('sel-camera').value = mode;
  }
  function placeCamera() {
    var target, eye;
    if (camMode === 'uav') {
      var yaw = pu[5];
      target = new THREE.Vector3(pu[0], pu[1], pu[2]);
      eye = new THREE.Vector3(pu[0] - 9 * Math.cos(yaw), pu[1] - 9 * Math.sin(yaw), pu[2] + 3.5);
    } else if (camMode === 'deck') {
      var dy = pd[5];
      target = new THREE.Vector3((pd[0] * 2 + pu[0]) / 3, (pd[1] * 2 + pu[1]) / 3,
                                 (pd[2] * 2 + pu[2]) / 3);
      eye = new THREE.Vector3(pd[0] - 13 * Math.cos(dy) + 5 * Math.sin(dy),
                              pd[1] - 13 * Math.sin(dy) - 5 * Math.cos(dy), pd[2] + 6);
    } else {
      // Orbit: the user's view travels with the deck.
      if (lastDeck) {
        var ddx = pd[0] - lastDeck[0], ddy = pd[1] - lastDeck[1];
        camera.position.x += ddx; camera.position.y += ddy;
        controls.target.x += ddx; controls.target.y += ddy;
      }
      lastDeck = [pd[0], pd[1], pd[2]];
      controls.update();
      return;
    }
    if (!camSmooth || !playing) camSmooth = eye.clone();
    else camSmooth.lerp(eye, 0.12);
    camera.position.copy(camSmooth);
    camera.lookAt(target);
  }

  // ------------------------------------------------------------------ HUD
  var el = function (id) { return document.getElementById(id); };
  var fmt = function (v, d) { return (typeof v === 'number' && isFinite(v)) ? v.toFixed(d) : '-'; };
  el('hud-horizon').textContent = 'Green: ' + HOR.label + '.';
  el('legend-horizon').textContent = 'MPC planned horizon (' + (H * HOR.step_s).toFixed(1) + ' s)';
  el('legend-title').textContent = (RUN.scenario_name || 'run') + ', seed ' + RUN.seed;
  (function fillMetrics() {
    var m = RUN.metrics || {};
    var rows = [
      ['outcome', RUN.success ? String(RUN.outcome) : RUN.outcome + ' (not a success)'],
      ['first contact', (RUN.first_contact_surface || '-') + ' at ' + fmt(RUN.first_contact_time_s, 2) + ' s'],
      ['position error', fmt(m.position_error_m, 3) + ' m'],
      ['horizontal velocity error', fmt(m.horizontal_velocity_error_mps, 3) + ' m/s'],
      ['vertical impact velocity', fmt(m.vertical_impact_velocity_mps, 3) + ' m/s'],
      ['roll / pitch / yaw error', fmt(m.roll_error_deg, 2) + ' / ' + fmt(m.pitch_error_deg, 2) + ' / ' +
                                   fmt(m.yaw_error_deg, 2) + ' deg'],
      ['landing duration', fmt(m.landing_duration_s, 2) + ' s'],
      ['total time', fmt(m.total_time_s, 2) + ' s'],
      ['aborted landings', String(m.aborted_landings === undefined ? '-' : m.aborted_landings)]
    ];
    var tb = el('metrics-table');
    rows.forEach(function (r) {
      var tr = document.createElement('tr');
      var a = document.createElement('td'); a.textContent = r[0];
      var b = document.createElement('td'); b.textContent = r[1];
      if (r[0] === 'outcome') b.className = RUN.success ? 'ok' : 'bad';
      tr.appendChild(a); tr.appendChild(b); tb.appendChild(tr);
    });
    el('metrics-title').textContent = RUN.touchdown ? 'Touchdown metrics' : 'End of the run: no touchdown on the pad';
  })();
  var metricsShownAt = isFinite(tContact) ? tContact : tEnd;

  // ------------------------------------------------------------------ frame
  var tNow = t0, playing = false, speed = 1;
  var scrub = el('scrub');
  scrub.min = t0; scrub.max = tEnd; scrub.step = 0.02;
  function renderAt(t) {
    tNow = Math.min(tEnd, Math.max(t0, t));
    var i = indexAt(tNow);
    poseAt(UAV, tNow, pu);
    poseAt(DECK, tNow, pd);
    uav.position.set(pu[0], pu[1], pu[2]);
    uav.rotation.set(pu[3], pu[4], pu[5], 'ZYX');
    boat.position.set(pd[0], pd[1], pd[2]);
    boat.rotation.set(pd[3], pd[4], pd[5], 'ZYX');
    updateSea(tNow, pd[0], pd[1]);
    updateHorizon(tNow);
    uavPath.geometry.setDrawRange(0, i + 1);
    deckPath.geometry.setDrawRange(0, i + 1);
    tdMarker.visible = isFinite(tContact) && tNow >= tContact;
    placeCamera();
    renderer.render(scene, camera);

    var state = TR.states[TR.state[i]], phase = TR.phases[TR.phase[i]];
    el('hud-time').textContent = 't = ' + tNow.toFixed(2) + ' s / ' + tEnd.toFixed(2) + ' s';
    el('hud-state').textContent = state;
    var ph = el('hud-phase');
    ph.textContent = 'phase ' + phase + (TR.feet[i] > 0 ? ' \u00b7 feet in contact: ' + TR.feet[i] : '');
    ph.className = 'phase-' + phase;
    var dxy = Math.hypot(pu[0] - pd[0], pu[1] - pd[1]);
    el('hud-rel').textContent = 'UAV to pad: ' + dxy.toFixed(2) + ' m horizontal, ' +
                                (pu[2] - pd[2]).toFixed(2) + ' m above';
    el('metrics').hidden = !(tNow >= metricsShownAt - 1e-9);
    if (document.activeElement !== scrub) scrub.value = tNow;
  }

  var lastMs = null;
  function loop(ms) {
    if (playing) {
      if (lastMs !== null) {
        var t = tNow + speed * Math.min(0.1, (ms - lastMs) / 1000);
        if (t >= tEnd) { t = tEnd; setPlaying(false); }
        renderAt(t);
      }
      lastMs = ms;
    } else {
      lastMs = null;
      if (camMode === 'orbit') renderAt(tNow);
    }
    requestAnimationFrame(loop);
  }
  function setPlaying(p) {
    if (p && tNow >= tEnd) tNow = t0;
    playing = p;
    el('btn-play').textContent = p ? 'Pause' : 'Play';
  }

  el('btn-play').addEventListener('click', function () { setPlaying(!playing); });
  el('sel-speed').addEventListener('change', function (e) { speed = parseFloat(e.target.value); });
  el('sel-camera').addEventListener('change', function (e) { setCamera(e.target.value); renderAt(tNow); });
  scrub.addEventListener('input', function () { renderAt(parseFloat(scrub.value)); });
  window.addEventListener('keydown', function (e) {
    if (e.target.tagName === 'SELECT') return;
    if (e.code === 'Space') { setPlaying(!playing); e.preventDefault(); }
    if (e.code === 'ArrowRight') renderAt(tNow + 0.2);
    if (e.code === 'ArrowLeft') renderAt(tNow - 0.2);
  });
  window.addEventListener('resize', function () {
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
    renderAt(tNow);
  });

  function timeOption(v) {
    if (v === 'end') return tEnd;
    if (v === 'touchdown') return isFinite(tContact) ? tContact + 0.05 : tEnd;
    var x = parseFloat(v);
    return isFinite(x) ? x : t0;
  }
  if (opts.speed) { speed = parseFloat(opts.speed) || 1; el('sel-speed').value = String(speed); }
  poseAt(UAV, t0, pu); poseAt(DECK, t0, pd);
  setCamera(['uav', 'deck', 'orbit'].indexOf(opts.cam) >= 0 ? opts.cam : 'uav');
  renderAt(opts.t !== undefined ? timeOption(opts.t) : t0);

  // ------------------------------------------------------------------ API and self-test
  window.deckland = {
    seek: renderAt, play: function () { setPlaying(true); }, pause: function () { setPlaying(false); },
    setCamera: function (m) { setCamera(m); renderAt(tNow); }, time: function () { return tNow; },
    data: D,
    // Debug hook: the planned-horizon line and what it shows now.
    horizon: function () {
      var obj = scene.getObjectByName('planned-horizon');
      return { in_scene: !!obj && obj.parent === scene && obj.type === 'Line', points: horizonCount,
               plan_index: horizonPlan, plan_t: horizonPlan >= 0 ? PLAN_T[horizonPlan] : null,
               first: horizonCount > 0 ? [horPts[0], horPts[1], horPts[2]] : null };
    }
  };

  function canvasStats() {
    var gl = renderer.getContext();
    var w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    var px = new Uint8Array(4 * w * h);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    var bg = scene.background, br = Math.round(bg.r * 255), bgc = Math.round(bg.g * 255),
        bb = Math.round(bg.b * 255);
    var colors = {}, distinct = 0, notBg = 0, lit = 0;
    for (var p = 0; p < px.length; p += 4) {
      var r = px[p], g = px[p + 1], b = px[p + 2];
      if (r + g + b > 0) ++lit;
      if (Math.abs(r - br) + Math.abs(g - bgc) + Math.abs(b - bb) > 24) ++notBg;
      var key = (r >> 3) << 10 | (g >> 3) << 5 | (b >> 3);
      if (!colors[key]) { colors[key] = 1; ++distinct; }
    }
    return { width: w, height: h, distinct_colors: distinct, non_background_fraction: notBg / (w * h),
             non_black_fraction: lit / (w * h) };
  }
  function waveDeckCorrelation() {
    // The boat rides the run's own sea: its heave follows the elevation at the pad.
    for (var c = 0; c < comps.length; ++c) if (comps[c].steepness !== 0) return null;
    var a = [], b = [];
    for (var i = 0; i < N; ++i) {
      if (!isFinite(DECK[6 * i + 2])) continue;
      a.push(DECK[6 * i + 2]);
      b.push(elevationAt(DECK[6 * i], DECK[6 * i + 1], T[i]));
    }
    if (a.length < 10) return null;
    var ma = 0, mb = 0;
    for (i = 0; i < a.length; ++i) { ma += a[i]; mb += b[i]; }
    ma /= a.length; mb /= b.length;
    var sab = 0, saa = 0, sbb = 0;
    for (i = 0; i < a.length; ++i) {
      sab += (a[i] - ma) * (b[i] - mb); saa += (a[i] - ma) * (a[i] - ma); sbb += (b[i] - mb) * (b[i] - mb);
    }
    return (saa > 0 && sbb > 0) ? sab / Math.sqrt(saa * sbb) : null;
  }
  if (selftest) {
    var res = { three_revision: THREE.REVISION, rows: N, t_start: t0, t_end: tEnd,
                horizon_kind: HOR.kind, plans: NPLAN };
    try {
      var cams = {};
      ['uav', 'deck', 'orbit'].forEach(function (m) {
        setCamera(m);
        renderAt(t0 + 0.5 * (tEnd - t0));
        cams[m] = canvasStats();
      });
      res.cameras = cams;
      setCamera('deck');
      renderAt(t0);
      res.canvas_start = canvasStats();
      res.metrics_hidden_at_start = el('metrics').hidden;
      // Scrub like a user: set the slider to its end and fire its input event.
      scrub.value = scrub.max;
      scrub.dispatchEvent(new Event('input'));
      res.time_after_scrub = tNow;
      res.canvas_end = canvasStats();
      var mEl = el('metrics');
      res.metrics_visible = !mEl.hidden && mEl.getBoundingClientRect().height > 0;
      res.metrics_text = mEl.textContent.replace(/\s+/g, ' ').trim();
      // The horizon at the middle of the landing phase (or of the run).
      var iLand = TR.phases.indexOf('LANDING'), tMid = t0 + 0.5 * (tEnd - t0);
      if (iLand >= 0) {
        for (var i = 0; i < N; ++i) if (TR.phase[i] === iLand) { tMid = T[i] + 0.5; break; }
      }
      renderAt(tMid);
      res.horizon_points = horizonCount;
      res.horizon = window.deckland.horizon();
      res.horizon_t_mid = tMid;
      // The UAV at that time, to compare with the horizon's first sample.
      var pm = poseAt(UAV, tMid, new Float64Array(6));
      res.uav_at_mid = [pm[0], pm[1], pm[2]];
      // Scrubbing to the next planner cycles shows other plans.
      var shown = {};
      for (var q = 0; q < 5; ++q) {
        renderAt(tMid + 0.1 * q);
        shown[window.deckland.horizon().plan_index] = 1;
      }
      res.horizon_plans_seen = Object.keys(shown).length;
      res.wave_deck_correlation = waveDeckCorrelation();
      // One animated frame through the play loop.
      setPlaying(true);
    } catch (e) {
      window.decklandErrors.push('selftest: ' + (e && e.stack ? e.stack : e));
    }
    res.errors = window.decklandErrors;
    res.warnings = window.decklandWarnings;
    var out = el('deckland-selftest');
    out.textContent = JSON.stringify(res);
    out.hidden = false;
  }
  requestAnimationFrame(loop);
})();
