function (P, D) {
  // One replay (see replay.rs): P is its element-id prefix, D its frames, column by column.
  "use strict";
  function $(k) { return document.getElementById(P + k); }
  var robot = $("robot"), body = $("body"), slider = $("slider"), btn = $("play"), speed = $("speed");
  var time = $("time"), info = $("info"), trail = $("trail"), cursor = $("cursor");
  var rays = [], gs = [], n = D.x.length, cur = 0, playing = false, last = null, acc = 0, k;
  for (k = 0; k < 8; k++) rays.push($("ir" + k));
  for (k = 0; k < 3; k++) gs.push($("gs" + k));
  function num(v) { return String(v).replace(/\B(?=(\d{3})+(?!\d))/g, ","); }
  function step(i) { return Math.min(D.first + i * D.every, D.steps); }
  function show(i) {
    cur = i;
    slider.value = i;
    robot.setAttribute("transform", "translate(" + D.x[i] + "," + D.y[i] + ") rotate(" + (-D.t[i]) + ")");
    body.setAttribute("fill", D.pal[D.c[i]]);
    for (var k = 0; k < 8; k++) {
      var lv = +D.ir[i].charAt(k), hit = (D.b[i] >> k) & 1, r = rays[k];
      r.setAttribute("x2", (D.m[k] * lv / 9).toFixed(1));
      r.setAttribute("stroke", hit ? "#d62728" : lv < 9 ? "#ff7f0e" : "#999");
      r.setAttribute("stroke-opacity", hit ? 1 : lv < 9 ? (1.2 - lv / 9).toFixed(2) : 0.4);
    }
    for (k = 0; k < 3; k++) if (gs[k]) gs[k].setAttribute("fill", (D.g[i] >> k) & 1 ? "#000" : "#fff");
    var pts = [];
    for (k = Math.max(0, i - D.trail); k <= i; k++) pts.push(D.x[k] + "," + D.y[k]);
    trail.setAttribute("points", pts.join(" "));
    cursor.setAttribute("transform", "translate(" + ((i + 0.5) * D.sw / n).toFixed(1) + ",0)");
    var s = step(i);
    time.textContent = "step " + num(s) + " of " + num(D.steps) + " \u00b7 " + (s * D.dt).toFixed(1) + " s";
    info.textContent = "action " + D.names[D.a[i]] + " \u00b7 reward " + D.rv[D.r[i]] +
      (D.ok.charAt(i) === "1" ? " (\u03c3: rewarded)" : "");
  }
  function tick(now) {
    if (!playing) return;
    if (last !== null) acc += (now - last) * D.fps * (+speed.value) / 1000;
    last = now;
    var adv = Math.floor(acc);
    acc -= adv;
    if (adv > 0) show(Math.min(n - 1, cur + adv));
    if (cur >= n - 1) { pause(); return; }
    requestAnimationFrame(tick);
  }
  function play() {
    if (cur >= n - 1) show(0);
    playing = true; last = null; acc = 0;
    btn.textContent = "Pause";
    requestAnimationFrame(tick);
  }
  function pause() { playing = false; btn.textContent = "Play"; }
  btn.addEventListener("click", function () { if (playing) pause(); else play(); });
  slider.addEventListener("input", function () { show(+slider.value); });
  show(0);
}
