// After a session (docs/console.md): each session's task starts, errors and marks; where a
// browser-playable video (WebM) is in the session's folder, a <video> that seeks to them.
'use strict';

const $ = (id) => document.getElementById(id);

async function list() {
  const sessions = await (await fetch('/api/sessions')).json();
  const ul = $('sessions');
  for (const s of sessions) {
    const li = document.createElement('li');
    const a = document.createElement('a');
    a.href = '#';
    a.textContent = s.study + ' / ' + s.participant;
    a.addEventListener('click', (e) => { e.preventDefault(); open(s.study, s.participant); });
    li.appendChild(a);
    ul.appendChild(li);
  }
}

async function open(study, participant) {
  const q = new URLSearchParams({ study, participant });
  const res = await fetch('/api/session?' + q);
  const page = await res.json();
  if (!res.ok) { $('message').textContent = page.error; return; }
  $('session-title').textContent = study + ' / ' + participant;
  const videos = $('videos');
  videos.replaceChildren();
  const players = [];
  for (const file of page.videos) {
    const video = document.createElement('video');
    players.push(video);
    video.controls = true;
    video.src = '/api/video?' + new URLSearchParams({ study, participant, file });
    videos.appendChild(video);
  }
  const ol = $('events');
  ol.replaceChildren();
  for (const line of page.events) {
    const li = document.createElement('li');
    li.className = line.kind;
    const what = line.kind + ' ' + (line.task || '') + ' ' + (line.label || line.type || '') + ' ' + (line.note || '') +
      (line.control ? ' ' + line.control : '') + (line.outcome ? ' ' + line.outcome : '');
    li.textContent = line.t.toFixed(2) + ' s  ' + what;
    if (players.length) {
      // Every eye to the same moment: they share the session's clock.
      li.addEventListener('click', () => { for (const v of players) { v.currentTime = line.t; v.play(); } });
      li.style.cursor = 'pointer';
    }
    ol.appendChild(li);
  }
}

list();
