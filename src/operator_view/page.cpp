// The status page's HTML and script (see status_page.h).  Plain HTML, no external resource: the
// phone in the field has no internet.
#include <string>

#include "cotton_rover/operator_view/status_page.h"

namespace cotton_rover {
namespace operator_view {

std::string pageHtml(double refresh_period, bool control) {
  const std::string refresh_ms = std::to_string(static_cast<int>(refresh_period * 1000.0 + 0.5));
  std::string html = R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>cotton_rover status</title>
<style>
body{font-family:sans-serif;margin:0.6em;font-size:17px;max-width:40em}
h1{font-size:1.2em;margin:0.2em 0}
table{border-collapse:collapse;width:100%}td{padding:0.15em 0.3em;border-bottom:1px solid #ddd}
td.v{font-weight:bold;text-align:right}
.warn{background:#fff3cd;border:2px solid #c90;padding:0.5em;margin:0.5em 0}
.stale{color:#999}
#problems li.ERROR{color:#b00;font-weight:bold}#problems li.WARN{color:#960}
button{font-size:1.1em;padding:0.6em 1em;margin:0.2em}
input{font-size:1.1em;padding:0.3em;width:14em}
#stop{background:#c00;color:#fff;font-weight:bold}
button:disabled{opacity:0.35}
</style></head>
<body data-refresh-ms=")" + refresh_ms + R"(" data-control=")" + (control ? "1" : "0") + R"(">
<h1>cotton_rover</h1>
<div id="link" class="stale">waiting for the rover&hellip;</div>
<table>
<tr><td>Harvest state</td><td class="v" id="state">&ndash;</td></tr>
<tr><td>Task</td><td class="v" id="task">&ndash;</td></tr>
<tr><td>Bolls picked</td><td class="v" id="picked">&ndash;</td></tr>
<tr><td>Attempted</td><td class="v" id="attempted">&ndash;</td></tr>
<tr><td>Failed / dropped / uncertain</td><td class="v" id="failed">&ndash;</td></tr>
<tr><td>Detected</td><td class="v" id="detected">&ndash;</td></tr>
<tr><td>Speed</td><td class="v" id="speed">&ndash;</td></tr>
<tr><td>Navigation</td><td class="v" id="navigation">&ndash;</td></tr>
<tr><td>Along the path</td><td class="v" id="progress">&ndash;</td></tr>
<tr><td>Distance / time</td><td class="v" id="distance">&ndash;</td></tr>
<tr><td>GPS fix</td><td class="v" id="gps">&ndash;</td></tr>
<tr><td>Position</td><td class="v" id="position">&ndash;</td></tr>
<tr><td>Pre-flight</td><td class="v" id="preflight">&ndash;</td></tr>
</table>
<h1>Faults and warnings</h1>
<ul id="problems"><li>&ndash;</li></ul>
<h1>Control</h1>
<div class="warn" id="estop-note"><b>The STOP button is a software stop, beside the rover's
physical emergency stop, never instead of it.</b> It goes over Wi-Fi and may arrive late or not
at all. In danger, press the physical e-stop on the rover.</div>
<form id="control" method="post" action="/api/command/stop">
<input id="token" name="token" type="password" autocomplete="off" placeholder="command token">
<br><button type="submit" id="pause" formaction="/api/command/pause">Pause</button>
<button type="submit" id="resume" formaction="/api/command/resume">Resume</button>
<button type="submit" id="stop" formaction="/api/command/stop">STOP (software)</button>
</form>
<div id="result"></div>
<div id="readonly" hidden>Read-only: the rover has no command token configured.</div>
<h1>Recent events</h1>
<ul id="events"><li>&ndash;</li></ul>
<script src="/app.js"></script>
</body></html>
)";
  return html;
}

const std::string& pageScript() {
  static const std::string script = R"JS('use strict';
const body = document.body;
const refreshMs = Number(body.dataset.refreshMs) || 1000;
const $ = (id) => document.getElementById(id);
const set = (id, text) => { $(id).textContent = text; };
const fmt = (v, digits, unit) => (v === null || v === undefined) ? '\u2013' : v.toFixed(digits) + (unit ? ' ' + unit : '');
function list(id, items, render) {
  const ul = $(id);
  ul.replaceChildren();
  if (!items.length) { const li = document.createElement('li'); li.textContent = 'none'; ul.appendChild(li); return; }
  for (const it of items) ul.appendChild(render(it));
}
function show(s) {
  const h = s.harvest, n = s.navigation, g = s.gps;
  set('link', 'updated ' + new Date().toLocaleTimeString());
  $('link').className = '';
  set('state', h.age === null ? 'no data' : (h.state || '\u2013'));
  set('task', h.estop ? 'E-STOP' : (h.paused ? 'paused' : (h.running ? 'running' : 'not running')));
  set('picked', String(h.picked));
  set('attempted', String(h.attempted));
  set('failed', h.failed + ' / ' + h.dropped + ' / ' + h.uncertain);
  set('detected', String(h.detected));
  set('speed', fmt(s.speed, 2, 'm/s'));
  set('navigation', n.age === null ? 'no data' : n.state + (n.message ? ' (' + n.message + ')' : ''));
  set('progress', fmt(n.progress, 1, 'm') + ' of ' + fmt(n.path_length, 1, 'm'));
  set('distance', fmt(h.distance, 1, 'm') + ' / ' + fmt(h.elapsed, 0, 's'));
  set('gps', g.fix + (g.sigma_h === null ? '' : ' \u00b1' + fmt(g.sigma_h, 3, 'm')));
  set('position', g.latitude === null ? '\u2013' : fmt(g.latitude, 7, '') + ', ' + fmt(g.longitude, 7, ''));
  set('preflight', s.preflight.ok === null ? 'no result' : (s.preflight.ok ? 'passed' : 'FAILED: ' + s.preflight.summary));
  list('problems', s.problems, (p) => { const li = document.createElement('li'); li.className = p.level;
    li.textContent = p.level + ' ' + p.source + ': ' + p.text; return li; });
  list('events', s.events.slice().reverse(), (e) => { const li = document.createElement('li'); li.textContent = e; return li; });
  $('readonly').hidden = s.control;
  for (const id of ['pause', 'resume', 'stop']) $(id).disabled = !s.control;
}
async function refresh() {
  try {
    const r = await fetch('/api/status', {cache: 'no-store'});
    if (!r.ok) throw new Error('HTTP ' + r.status);
    show(await r.json());
  } catch (e) {
    set('link', 'NO ANSWER from the rover (' + e.message + ')');
    $('link').className = 'stale';
  }
}
$('control').addEventListener('submit', async (ev) => {
  ev.preventDefault();
  const name = (ev.submitter && ev.submitter.id) || 'stop';
  const token = $('token').value;
  const headers = token ? {'Authorization': 'Bearer ' + token} : {};
  try {
    const r = await fetch('/api/command/' + name, {method: 'POST', headers: headers});
    set('result', r.status + ' ' + (await r.text()));
  } catch (e) {
    set('result', name + ' NOT SENT: ' + e.message);
  }
  refresh();
});
if (body.dataset.control !== '1') { $('readonly').hidden = false; for (const id of ['pause', 'resume', 'stop']) $(id).disabled = true; }
refresh();
setInterval(refresh, refreshMs);
)JS";
  return script;
}

}  // namespace operator_view
}  // namespace cotton_rover
