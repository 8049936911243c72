// The page's layout and style, built by script so that `utm view` only has to embed one bundle
// and the data: a 3-D view filling the window, a control bar (play/pause, speed, time slider,
// clock) and a side panel (title, run summary, legend, selected drone, event list).

const CSS = `
html, body { margin: 0; height: 100%; font: 13px/1.35 system-ui, sans-serif; color: #222; }
body { display: flex; }
#main { flex: 1; display: flex; flex-direction: column; min-width: 0; }
#view { flex: 1; position: relative; min-height: 0; }
#bar { display: flex; gap: 8px; align-items: center; padding: 6px 8px; background: #eceae4; }
#time { flex: 1; }
#side { width: 300px; padding: 8px 10px; overflow-y: auto; background: #fafaf8;
        border-left: 1px solid #ddd; }
#side h1 { font-size: 15px; margin: 0 0 6px; }
#side h2 { font-size: 13px; margin: 10px 0 4px; }
#summary, #info { white-space: pre-wrap; font-family: ui-monospace, monospace; font-size: 12px; }
#legend span { display: inline-block; margin-right: 8px; }
#legend i { display: inline-block; width: 10px; height: 10px; border-radius: 5px;
            margin-right: 3px; vertical-align: -1px; }
#events { list-style: none; padding: 0; margin: 0; font-size: 12px; }
#events li { cursor: pointer; padding: 1px 3px; border-left: 4px solid #ccc; margin: 1px 0; }
#events li.los { border-color: #ffbf00; } #events li.nmac { border-color: #ff7f0e; }
#events li.collision { border-color: #e00000; font-weight: bold; }
#drone { width: 100%; }
`;

const LEGEND = [
  ['#1f77b4', 'hero / cooperative'], ['#2ca02c', 'friend'], ['#7f7f7f', 'non-cooperative'],
  ['#d62728', 'adversary / interceptor'], ['#ffbf00', 'LoS'], ['#ff7f0e', 'NMAC'],
  ['#e00000', 'collision'],
];

/// Creates the elements main.js uses (ids: view, bar, play, speed, time, clock, title, summary,
/// drone, info, event-filter, events) in document.body.
export function buildLayout() {
  const style = document.createElement('style');
  style.textContent = CSS;
  document.head.appendChild(style);
  const legend = LEGEND.map(([c, name]) => `<span><i style="background:${c}"></i>${name}</span>`)
                     .join('');
  const layout = document.createElement('div');
  layout.style.display = 'contents';
  layout.innerHTML = `
<div id="main">
  <div id="view"></div>
  <div id="bar">
    <button id="play">Play</button>
    <select id="speed" title="replay speed">
      <option value="0.5">0.5x</option><option value="1" selected>1x</option>
      <option value="2">2x</option><option value="5">5x</option><option value="20">20x</option>
    </select>
    <input id="time" type="range">
    <span id="clock"></span>
  </div>
</div>
<div id="side">
  <h1 id="title"></h1>
  <div id="summary"></div>
  <div id="legend">${legend}</div>
  <h2>Selected drone</h2>
  <select id="drone"><option value="-1">(none)</option></select>
  <div id="info"></div>
  <h2>Events (entries into LoS, NMAC, collision)</h2>
  <select id="event-filter" title="which events to list">
    <option value="los">all</option><option value="nmac">NMAC and collisions</option>
    <option value="collision">collisions</option>
  </select>
  <ul id="events"></ul>
</div>`;
  document.body.insertBefore(layout, document.body.firstChild);
}
