// The operator's console (docs/console.md): one page for the operator and every observer.
// Everything it shows comes from this daemon's API; it sends requests as JSON with the
// operator's token (if given) in a header - never in a URL.
'use strict';

const $ = (id) => document.getElementById(id);
const state = { token: sessionStorage.getItem('imp-token') || '', markerType: '', task: null, errors: 0, study: null };

function show(text, ok) {
  $('message').textContent = text;
  $('message').className = ok ? 'ok' : '';
}

async function send(request) {
  const headers = { 'Content-Type': 'application/json' };
  if (state.token) headers['X-IMP-Token'] = state.token;
  const res = await fetch('/api/request', { method: 'POST', headers, body: JSON.stringify(request) });
  const reply = await res.json();
  if (reply.ok) show(request.cmd + ': done', true);
  else show(reply.error.startsWith(request.cmd) ? reply.error : request.cmd + ': ' + reply.error, false);
  return reply;
}

async function whoami() {
  const headers = state.token ? { 'X-IMP-Token': state.token } : {};
  const me = await (await fetch('/api/whoami', { headers })).json();
  $('role').textContent = me.operator ? 'operator' : 'observer';
  $('role').className = 'badge' + (me.operator ? ' operator' : '');
}

function cell(row, text) {
  const td = document.createElement('td');
  td.textContent = text;
  row.appendChild(td);
}

async function health() {
  try {
    const s = await (await fetch('/api/status')).json();
    const rows = [['state', s.state], ['tracking', s.tracking], ['fps', s.fps], ['deadline misses', s.deadline_misses],
      ['CPU p99 ms', s.cpu_frame_ms_p99 + ' / ' + s.budget_ms], ['model', s.model], ['haptic loop', s.haptics],
      ['disk free MB', s.disk_free_mb]];
    const table = $('health');
    table.replaceChildren();
    for (const [k, v] of rows) { const tr = table.insertRow(); cell(tr, k); cell(tr, String(v)); }
    $('session').textContent = s.session || 'none';
    taskProgress(s.task);
    if (s.study && (!state.study || state.study.file !== s.study)) loadStudy();
  } catch (e) { show('the daemon does not answer', false); }
  if (state.task) $('task-elapsed').textContent = ((Date.now() - state.task.started) / 1000).toFixed(1);
}

// The daemon judges the condition on the model's state every frame; the page shows its
// last verdict and the values it read ("waiting": the model has not yet taken the task's
// reset events, so the state is still the last task's).
function taskProgress(task) {
  $('task-condition').textContent = task ? (task.condition || 'none') : '-';
  $('task-success').textContent = task ? task.success_now : '-';
  $('task-success').className = task && task.success_now === 'yes' ? 'ok' : '';
  $('task-states').textContent = task ? Object.entries(task.states).map(([k, v]) => k + '=' + v).join(' ') : '';
}

async function loadStudy() {
  const res = await fetch('/api/study');
  if (!res.ok) return;
  const st = await res.json();
  state.study = st;
  $('study-name').textContent = st.study;
  $('study-file').textContent = st.file;
  const group = $('group');
  group.replaceChildren();
  for (const g of st.groups) group.add(new Option(g.id + ' - ' + g.name, g.id));
  markerButtons(st.markers);
  questionnaires(st.questionnaires);
}

function markerButtons(markers) {
  const box = $('marker-types');
  box.replaceChildren();
  for (const m of markers) {
    const b = document.createElement('button');
    b.type = 'button';
    b.id = 'marker-' + m.id;
    b.className = 'marker';
    b.style.background = m.colour;
    b.textContent = m.label + ' (' + m.severity + ')';
    b.addEventListener('click', () => {
      state.markerType = state.markerType === m.id ? '' : m.id;
      for (const other of box.children) other.classList.toggle('chosen', other === b && state.markerType !== '');
    });
    box.appendChild(b);
  }
}

function questionnaires(list) {
  const box = $('questions');
  box.replaceChildren();
  for (const q of list) {
    const h = document.createElement('h3');
    h.textContent = q.id + ' (' + q.when + ' the tasks)';
    box.appendChild(h);
    const labels = new Map(q.scale.labels.map((l) => [l.value, l.label]));
    for (const item of q.items) {
      const p = document.createElement('p');
      p.className = 'scale';
      p.append(item.text || item.id, ' ');
      for (let v = q.scale.min; v <= q.scale.max; v += 1) {
        const label = document.createElement('label');
        const radio = document.createElement('input');
        radio.type = 'radio';
        radio.name = 'q-' + q.id + '-' + item.id;
        radio.value = String(v);
        radio.addEventListener('change', () => send({ cmd: 'answer', questionnaire: q.id, item: item.id, value: v }));
        label.append(radio, ' ' + v + (labels.has(v) ? ' ' + labels.get(v) : ''));
        p.appendChild(label);
      }
      box.appendChild(p);
    }
  }
}

function describe(line) {
  const skip = new Set(['seq', 't', 'frame', 'mono_ns', 'wall', 'kind']);
  return Object.entries(line).filter(([k]) => !skip.has(k)).map(([k, v]) => k + '=' + JSON.stringify(v)).join(' ');
}

function markEditor(li, line) {
  const input = document.createElement('input');
  input.className = 'mark-edit';
  input.size = 30;
  input.value = line.note || '';
  const save = document.createElement('button');
  save.type = 'button';
  save.className = 'mark-save';
  save.textContent = 'Correct note';
  save.addEventListener('click', () => send({ cmd: 'edit-mark', mark: line.mark, note: input.value }));
  li.append(' ', input, save);
}

// Scrolled to the newest line once a frame, not per line: a page that opens late gets
// hundreds of lines at once, and a layout per line would keep it behind the session.
let scrollPending = false;
function followEnd() {
  if (scrollPending) return;
  scrollPending = true;
  requestAnimationFrame(() => {
    scrollPending = false;
    const ol = $('timeline');
    // Not while someone corrects a note in it: the line would move away under the cursor.
    if (ol.contains(document.activeElement)) return;
    ol.scrollTop = ol.scrollHeight;
  });
}

function onLine(line) {
  const li = document.createElement('li');
  li.className = line.kind;
  li.dataset.kind = line.kind;
  li.dataset.seq = line.seq;
  li.textContent = line.t.toFixed(2) + ' ' + line.kind + ' ' + describe(line);
  if (line.kind === 'mark' && line.mark !== undefined) markEditor(li, line);
  $('timeline').appendChild(li);
  followEnd();
  if (line.kind === 'task_start') {
    state.task = { started: Date.parse(line.wall) };
    state.errors = 0;
    const task = state.study && state.study.tasks.find((t) => t.id === line.task);
    $('task-id').textContent = line.task;
    $('task-title').textContent = task ? task.title : '';
    $('task-instruction').textContent = line.instruction;
    $('task-errors').textContent = '0';
  } else if (line.kind === 'error') {
    $('task-errors').textContent = String(++state.errors);
  } else if (line.kind === 'task_end' || line.kind === 'session_end') {
    state.task = null;
  }
}

function follow() {
  const events = new EventSource('/api/events');
  // A new session clears the timeline; the end of one leaves its lines to read.
  events.addEventListener('session', (e) => {
    if (!e.data) return;
    $('timeline').replaceChildren();
    state.task = null;
    $('session').textContent = e.data.split('/').pop();
  });
  events.addEventListener('line', (e) => {
    try { onLine(JSON.parse(e.data)); } catch (err) { /* a line that is not JSON: not the session's */ }
  });
}

function wire() {
  $('token').value = state.token;
  $('token-form').addEventListener('submit', (e) => {
    e.preventDefault();
    state.token = $('token').value.trim();
    sessionStorage.setItem('imp-token', state.token);
    whoami();
  });
  $('start-form').addEventListener('submit', (e) => {
    e.preventDefault();
    // raw only when ticked: unticked leaves the daemon's session.raw to decide.
    const raw = $('raw').checked ? { raw: true } : {};
    send({ cmd: 'start-session', name: $('participant').value.trim(), group: $('group').value, ...raw });
  });
  $('next').addEventListener('click', () => send({ cmd: 'next-task' }));
  $('abort').addEventListener('click', () => send({ cmd: 'abort-task' }));
  $('stop').addEventListener('click', () => send({ cmd: 'stop-session' }));
  $('put-mark').addEventListener('click', () => {
    const request = { cmd: 'mark', note: $('mark-note').value };
    if (state.markerType) request.type = state.markerType;
    send(request);
  });
}

wire();
whoami();
loadStudy();
follow();
health();
setInterval(health, 1000);
