// The interactive viewer of a harness report (report_viewer.h writes the data
// it reads). Plain JavaScript, no libraries, nothing fetched: the float
// images arrive in the page as one base64 zlib stream of byte-shuffled planes.
(function () {
  'use strict';
  const root = document.getElementById('vkvr-viewer');
  if (!root) return;
  const manifest = JSON.parse(document.getElementById('vkvr-manifest').textContent);
  const result = JSON.parse(document.getElementById('vkvr-result').textContent);
  const W = manifest.width, H = manifest.height, N = W * H;
  const VIEWS = ['A', 'B', 'D', 'NF', 'X', 'SD'];
  const CAPTIONS = {
    A: 'A (under test)', B: 'B (benchmark)', D: 'D = A − B', NF: 'NF (noise-filtered D)',
    X: 'X = D − NF (noise)', SD: 'SD = NF − M_bias (structured)',
  };
  const state = {
    layout: 'side', channel: 'combined', exposure: 0, transfer: 'linear', colormap: 'grey', range: 0.5,
    flipShows: 'A', overlays: new Set(), selection: null, drag: null, pointer: null, highlight: null,
  };
  let planes = null;
  const panels = {};

  // ---- data ---------------------------------------------------------------
  function base64Bytes(text) {
    const binary = atob(text.replace(/\s+/g, ''));
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    return bytes;
  }

  async function inflate(bytes) {
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
    return new Uint8Array(await new Response(stream).arrayBuffer());
  }

  // f32 planes are stored byte plane by byte plane (all first bytes, then all
  // second bytes, ...), which deflate compresses far better than floats.
  function decodePlane(bytes, p) {
    if (p.type === 'u8') return bytes.subarray(p.offset, p.offset + N);
    const out = new Uint8Array(4 * N);
    for (let k = 0; k < 4; ++k) {
      const src = p.offset + k * N;
      for (let i = 0; i < N; ++i) out[4 * i + k] = bytes[src + i];
    }
    return new Float32Array(out.buffer);
  }

  // The shortest decimal that reads back as the same 32-bit float.
  function f32Text(v) {
    if (!Number.isFinite(v)) return String(v);
    for (let p = 1; p <= 9; ++p) {
      const s = String(Number(v.toPrecision(p)));
      if (Math.fround(Number(s)) === v) return s;
    }
    return String(v);
  }

  function shortText(v) {
    return Number.isFinite(v) ? String(Number(v.toPrecision(4))) : '–';
  }

  // ---- colour ---------------------------------------------------------------
  function srgb(v) {
    return v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055;
  }

  function byte(v) {
    return v <= 0 ? 0 : v >= 1 ? 255 : Math.round(v * 255);
  }

  function lerpStops(stops, t) {
    t = Math.min(1, Math.max(0, t));
    const x = t * (stops.length - 1), i = Math.min(stops.length - 2, Math.floor(x)), f = x - i;
    return [0, 1, 2].map((c) => stops[i][c] + (stops[i + 1][c] - stops[i][c]) * f);
  }

  const DIVERGING = [[59, 76, 192], [141, 176, 254], [221, 221, 221], [244, 154, 123], [180, 4, 38]];
  const MAGNITUDE = [[0, 0, 4], [87, 16, 110], [188, 55, 84], [249, 142, 9], [252, 255, 164]];

  // Signed difference v (range ±r) to [R, G, B] bytes.
  const COLORMAPS = {
    grey: { label: 'grey: v / r + 0.5 (the paper\'s)', map: (v, r) => { const g = byte(0.5 * v / r + 0.5); return [g, g, g]; } },
    redblue: { label: 'red: A brighter, blue: A darker', map: (v, r) => { const m = byte(Math.abs(v) / r); return v > 0 ? [m, 0, 0] : [0, 0, m]; } },
    diverging: { label: 'diverging blue–white–red', map: (v, r) => lerpStops(DIVERGING, 0.5 * v / r + 0.5).map(Math.round) },
    magnitude: { label: 'magnitude |v| (dark to bright)', map: (v, r) => lerpStops(MAGNITUDE, Math.abs(v) / r).map(Math.round) },
  };

  function viewPlane(view) {
    return planes[view + '.' + state.channel];
  }

  function renderBase(view) {
    const image = new ImageData(W, H), px = image.data;
    if (view === 'A' || view === 'B') {
      const gain = Math.pow(2, state.exposure), tf = state.transfer === 'srgb' ? srgb : (v) => v;
      const r = planes[view + '.R'], g = planes[view + '.G'], b = planes[view + '.B'];
      for (let i = 0; i < N; ++i) {
        px[4 * i] = byte(tf(r[i] * gain));
        px[4 * i + 1] = byte(tf(g[i] * gain));
        px[4 * i + 2] = byte(tf(b[i] * gain));
        px[4 * i + 3] = 255;
      }
    } else {
      const values = viewPlane(view), map = COLORMAPS[state.colormap].map, range = state.range;
      for (let i = 0; i < N; ++i) {
        const c = map(values[i], range);
        px[4 * i] = c[0];
        px[4 * i + 1] = c[1];
        px[4 * i + 2] = c[2];
        px[4 * i + 3] = 255;
      }
    }
    for (const o of manifest.overlays) {
      if (!state.overlays.has(o.name)) continue;
      const lines = planes[o.plane];
      for (let i = 0; i < N; ++i)
        if (lines[i]) {
          px[4 * i] = o.rgb[0];
          px[4 * i + 1] = o.rgb[1];
          px[4 * i + 2] = o.rgb[2];
        }
    }
    return image;
  }

  // ---- layout ---------------------------------------------------------------
  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === 'text') e.textContent = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v);
    }
    for (const c of children) e.append(c);
    return e;
  }

  function select(name, options, value, onchange) {
    const s = el('select', { name: name, onchange: () => onchange(s.value) });
    for (const [v, label] of options) {
      const o = el('option', { value: v, text: label });
      if (String(v) === String(value)) o.selected = true;
      s.append(o);
    }
    return s;
  }

  function makePanel(view) {
    const image = el('canvas', { class: 'vv-image', width: W, height: H });
    const ui = el('canvas', { class: 'vv-ui' });
    const caption = el('figcaption', { text: CAPTIONS[view] || view });
    const figure = el('figure', { class: 'vv-panel', 'data-view': view }, el('div', { class: 'vv-stack' }, image, ui), caption);
    const panel = { view, figure, image, ui, caption };
    ui.addEventListener('pointermove', (e) => pointerMove(panel, e));
    ui.addEventListener('pointerleave', () => { state.pointer = null; drawUi(); });
    ui.addEventListener('pointerdown', (e) => {
      ui.setPointerCapture(e.pointerId);
      state.drag = { x0: pixelOf(panel, e).x, y0: pixelOf(panel, e).y };
    });
    ui.addEventListener('pointerup', (e) => pointerUp(panel, e));
    return panel;
  }

  function sizePanels() {
    const target = state.layout === 'side' ? 256 : 640;
    let zoom = target / Math.max(W, H);
    if (zoom >= 1) zoom = Math.floor(zoom);
    for (const p of Object.values(panels)) {
      const w = Math.max(1, Math.round(W * zoom)), h = Math.max(1, Math.round(H * zoom));
      p.image.style.width = w + 'px';
      p.image.style.height = h + 'px';
      p.ui.width = w;
      p.ui.height = h;
      p.zoom = zoom;
    }
  }

  function visiblePanels() {
    return state.layout === 'side' ? VIEWS.map((v) => panels[v]) : [panels.flip];
  }

  function render() {
    const bases = {};
    for (const p of visiblePanels()) {
      const view = p.view === 'flip' ? state.flipShows : p.view;
      bases[view] = bases[view] || renderBase(view);
      p.image.getContext('2d').putImageData(bases[view], 0, 0);
      if (p.view === 'flip') p.caption.textContent = 'flip: showing ' + CAPTIONS[view] + ' (press F)';
    }
    root.dataset.flipShows = state.flipShows;
    drawUi();
  }

  function setLayout(layout) {
    state.layout = layout;
    for (const v of VIEWS) panels[v].figure.hidden = layout !== 'side';
    panels.flip.figure.hidden = layout !== 'flip';
    sizePanels();
    render();
  }

  function flip() {
    state.flipShows = state.flipShows === 'A' ? 'B' : 'A';
    if (state.layout === 'flip') render();
  }

  // ---- pointer: magnifier, read-out, rectangle --------------------------------
  function pixelOf(panel, e) {
    const r = panel.ui.getBoundingClientRect();
    const x = Math.floor((e.clientX - r.left) / r.width * W), y = Math.floor((e.clientY - r.top) / r.height * H);
    return { x: Math.min(W - 1, Math.max(0, x)), y: Math.min(H - 1, Math.max(0, y)) };
  }

  function pointerMove(panel, e) {
    state.pointer = pixelOf(panel, e);
    if (state.drag) state.drag.x1 = state.pointer.x, state.drag.y1 = state.pointer.y;
    readOut(state.pointer);
    drawUi();
  }

  function pointerUp(panel, e) {
    const d = state.drag;
    state.drag = null;
    if (!d) return;
    const p = pixelOf(panel, e);
    if (p.x !== d.x0 || p.y !== d.y0) {
      state.selection = { x0: Math.min(d.x0, p.x), y0: Math.min(d.y0, p.y), x1: Math.max(d.x0, p.x) + 1, y1: Math.max(d.y0, p.y) + 1 };
      histograms();
    }
    drawUi();
  }

  const LOUPE_RADIUS = 7;

  function drawUi() {
    for (const p of visiblePanels()) {
      const ctx = p.ui.getContext('2d'), z = p.ui.width / W;
      ctx.clearRect(0, 0, p.ui.width, p.ui.height);
      const rect = state.drag && state.drag.x1 !== undefined
        ? { x0: Math.min(state.drag.x0, state.drag.x1), y0: Math.min(state.drag.y0, state.drag.y1),
            x1: Math.max(state.drag.x0, state.drag.x1) + 1, y1: Math.max(state.drag.y0, state.drag.y1) + 1 }
        : state.selection;
      if (rect) {
        ctx.setLineDash([4, 3]);
        ctx.strokeStyle = '#ffff00';
        ctx.strokeRect(rect.x0 * z + 0.5, rect.y0 * z + 0.5, (rect.x1 - rect.x0) * z - 1, (rect.y1 - rect.y0) * z - 1);
        ctx.setLineDash([]);
      }
      if (state.highlight) {
        const [x, y, w, h] = state.highlight.bbox;
        ctx.lineWidth = 2;
        ctx.strokeStyle = '#00ffff';
        ctx.strokeRect(x * z - 1, y * z - 1, w * z + 2, h * z + 2);
        ctx.lineWidth = 1;
      }
      if (state.pointer) drawLoupe(p, ctx, z);
    }
  }

  function drawLoupe(p, ctx, z) {
    const { x, y } = state.pointer;
    // 15 x 15 pixels, at most 150 screen pixels and under half the view.
    const LOUPE_SIZE = Math.min(150, Math.round(0.45 * p.ui.width));
    const cx = (x + 0.5) * z, cy = (y + 0.5) * z, n = 2 * LOUPE_RADIUS + 1, cell = LOUPE_SIZE / n;
    let lx = cx + 16, ly = cy + 16;
    if (lx + LOUPE_SIZE > p.ui.width) lx = cx - 16 - LOUPE_SIZE;
    if (ly + LOUPE_SIZE > p.ui.height) ly = cy - 16 - LOUPE_SIZE;
    lx = Math.max(0, lx), ly = Math.max(0, ly);
    ctx.fillStyle = '#000';
    ctx.fillRect(lx, ly, LOUPE_SIZE, LOUPE_SIZE);
    ctx.imageSmoothingEnabled = false;
    // Source pixels outside the image stay black.
    const sx0 = Math.max(0, x - LOUPE_RADIUS), sy0 = Math.max(0, y - LOUPE_RADIUS);
    const sx1 = Math.min(W, x + LOUPE_RADIUS + 1), sy1 = Math.min(H, y + LOUPE_RADIUS + 1);
    ctx.drawImage(p.image, sx0, sy0, sx1 - sx0, sy1 - sy0, lx + (sx0 - x + LOUPE_RADIUS) * cell,
      ly + (sy0 - y + LOUPE_RADIUS) * cell, (sx1 - sx0) * cell, (sy1 - sy0) * cell);
    ctx.strokeStyle = '#ffffff';
    ctx.strokeRect(lx + 0.5, ly + 0.5, LOUPE_SIZE - 1, LOUPE_SIZE - 1);
    ctx.strokeStyle = '#ff00ff';
    ctx.strokeRect(lx + LOUPE_RADIUS * cell, ly + LOUPE_RADIUS * cell, cell, cell);
    ctx.strokeRect(cx - z / 2 - 1, cy - z / 2 - 1, z + 2, z + 2);
  }

  function readOut(p) {
    const i = p.y * W + p.x;
    root.querySelector('[data-readout="pixel"]').textContent = p.x + ', ' + p.y;
    root.querySelector('[data-readout="mask"]').textContent = planes.mask[i] ? 'volume (non-background)' : 'background';
    for (const cell of root.querySelectorAll('[data-plane]')) cell.textContent = f32Text(planes[cell.dataset.plane][i]);
  }

  // ---- histograms of the selection --------------------------------------------
  function histograms() {
    const s = state.selection || { x0: 0, y0: 0, x1: W, y1: H };
    root.querySelector('[data-readout="selection"]').textContent =
      'x ' + s.x0 + '–' + (s.x1 - 1) + ', y ' + s.y0 + '–' + (s.y1 - 1) + ' (channel ' + state.channel + ')';
    for (const view of ['D', 'NF', 'X', 'SD']) {
      const values = viewPlane(view), picked = [];
      for (let y = s.y0; y < s.y1; ++y)
        for (let x = s.x0; x < s.x1; ++x) if (planes.mask[y * W + x]) picked.push(values[y * W + x]);
      drawHistogram(view, picked);
    }
  }

  function drawHistogram(view, values) {
    const box = root.querySelector('[data-hist="' + view + '"]');
    const canvas = box.querySelector('canvas'), ctx = canvas.getContext('2d');
    const stats = box.querySelector('.vv-stats');
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    box.dataset.count = values.length;
    if (!values.length) {
      stats.textContent = view + ': no non-background pixels in the selection';
      return;
    }
    let lo = Infinity, hi = -Infinity, sum = 0;
    for (const v of values) lo = Math.min(lo, v), hi = Math.max(hi, v), sum += v;
    const bins = new Array(64).fill(0), span = hi > lo ? hi - lo : 1;
    for (const v of values) bins[Math.min(63, Math.floor((v - lo) / span * 64))]++;
    const peak = Math.max(...bins), bw = canvas.width / 64;
    ctx.fillStyle = '#2878b4';
    bins.forEach((c, i) => {
      const h = c / peak * (canvas.height - 2);
      ctx.fillRect(i * bw, canvas.height - h, Math.max(1, bw - 1), h);
    });
    stats.textContent = view + ': n = ' + values.length + ', mean ' + shortText(sum / values.length) + ', min ' +
      shortText(lo) + ', max ' + shortText(hi);
  }

  // ---- blobs --------------------------------------------------------------------
  function blobTable() {
    const box = root.querySelector('.vv-blobs');
    box.replaceChildren(el('h3', { text: 'Blobs of |SD|, channel ' + state.channel + ' (hover a row to see it)' }));
    const table = el('table', {}, el('tr', {}, ...['threshold', '#', 'pixels', 'bbox x y w h', 'centroid', 'peak', 'alignment']
      .map((t) => el('th', { text: t }))));
    const levels = result.channels[state.channel].structured.blobs;
    levels.forEach((level, l) => {
      if (!level.regions.length)
        table.append(el('tr', {}, el('td', { text: shortText(level.threshold) }), el('td', { text: 'none', colspan: 6 })));
      level.regions.forEach((r, k) => {
        const row = el('tr', { class: 'vv-blob', 'data-blob': l + ':' + k },
          el('td', { text: shortText(level.threshold) }), el('td', { text: String(k + 1) }),
          el('td', { text: String(r.pixels) }), el('td', { text: r.bbox.join(' ') }),
          el('td', { text: r.centroid.map(shortText).join(', ') }), el('td', { text: shortText(r.peak) }),
          el('td', { text: r.alignment || '' }));
        row.addEventListener('mouseenter', () => {
          state.highlight = r;
          root.dataset.highlight = l + ':' + k;
          row.classList.add('vv-hover');
          drawUi();
        });
        row.addEventListener('mouseleave', () => {
          state.highlight = null;
          delete root.dataset.highlight;
          row.classList.remove('vv-hover');
          drawUi();
        });
        table.append(row);
      });
    });
    box.append(table);
  }

  // ---- controls -------------------------------------------------------------
  function controls() {
    const exposureLabel = el('span', { class: 'vv-exposure' });
    const showExposure = () => {
      exposureLabel.textContent = (state.exposure >= 0 ? '+' : '') + state.exposure + ' stops (×' +
        shortText(Math.pow(2, state.exposure)) + ')';
    };
    showExposure();
    const exposure = el('input', { type: 'range', name: 'exposure', min: -10, max: 10, step: 0.25, value: 0 });
    exposure.addEventListener('input', () => { state.exposure = Number(exposure.value); showExposure(); render(); });
    const overlayToggles = manifest.overlays.map((o) => {
      const box = el('input', { type: 'checkbox', name: 'overlay', value: o.name });
      box.addEventListener('change', () => {
        box.checked ? state.overlays.add(o.name) : state.overlays.delete(o.name);
        render();
      });
      const swatch = el('span', { class: 'vv-swatch', style: 'background:rgb(' + o.rgb.join(',') + ')' });
      return el('label', { title: o.description }, box, swatch, o.name);
    });
    const ranges = [0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.001, 0.0001].map((r) => [r, '±' + r]);
    return el('div', { class: 'vv-controls' },
      el('label', {}, 'view ', select('layout', [['side', 'side by side'], ['flip', 'A/B flip']], state.layout, setLayout)),
      el('button', { type: 'button', name: 'flip', text: 'flip A/B (F)', onclick: () => { if (state.layout !== 'flip') setLayout('flip'); else flip(); } }),
      el('label', {}, 'channel ', select('channel', ['R', 'G', 'B', 'combined'].map((c) => [c, c]), state.channel,
        (c) => { state.channel = c; render(); histograms(); blobTable(); if (state.pointer) readOut(state.pointer); })),
      el('label', {}, 'exposure of A, B ', exposure, exposureLabel),
      el('label', {}, 'display ', select('transfer', [['linear', 'linear, clamped'], ['srgb', 'sRGB']], state.transfer,
        (t) => { state.transfer = t; render(); })),
      el('label', {}, 'differences ', select('colormap', Object.entries(COLORMAPS).map(([k, m]) => [k, m.label]),
        state.colormap, (c) => { state.colormap = c; render(); })),
      el('label', {}, 'range ', select('range', ranges, state.range, (r) => { state.range = Number(r); render(); })),
      el('span', { class: 'vv-overlays' }, 'overlays: ', ...(overlayToggles.length ? overlayToggles : ['none'])),
      el('button', { type: 'button', name: 'reset', text: 'whole image', onclick: () => { state.selection = null; histograms(); drawUi(); } }));
  }

  function readoutTable() {
    const head = el('tr', {}, el('th', { text: '' }), ...['R', 'G', 'B', 'combined'].map((c) => el('th', { text: c })));
    const rows = ['A', 'B', 'D', 'NF', 'X', 'SD'].map((v) => el('tr', {}, el('th', { text: v }),
      ...['R', 'G', 'B', 'combined'].map((c) => (v === 'A' || v === 'B') && c === 'combined'
        ? el('td', { text: '' }) : el('td', { 'data-plane': v + '.' + c, text: '' }))));
    return el('div', { class: 'vv-readout' },
      el('p', {}, 'pixel ', el('b', { 'data-readout': 'pixel', text: '–' }), ': ', el('span', { 'data-readout': 'mask', text: 'move the pointer over a picture' })),
      el('table', {}, head, ...rows),
      el('p', { class: 'vv-note', text: 'Raw 32-bit values the metrics were computed from (x right, y down from the top-left pixel).' }));
  }

  function histogramBoxes() {
    return el('div', { class: 'vv-hists' },
      el('p', {}, 'histograms over the non-background pixels of ', el('span', { 'data-readout': 'selection' }),
        ' — drag a rectangle on a picture to choose another'),
      ...['D', 'NF', 'X', 'SD'].map((v) => el('div', { class: 'vv-hist', 'data-hist': v },
        el('canvas', { width: 256, height: 64 }), el('div', { class: 'vv-stats' }))));
  }

  async function start() {
    const bytes = await inflate(base64Bytes(document.getElementById('vkvr-planes').textContent));
    planes = {};
    for (const p of manifest.planes) planes[p.name] = decodePlane(bytes, p);
    for (const v of VIEWS) panels[v] = makePanel(v);
    panels.flip = makePanel('flip');
    root.replaceChildren(
      el('h2', { text: 'Explore' }), controls(),
      el('div', { class: 'vv-main' },
        el('div', { class: 'vv-panels' }, ...VIEWS.map((v) => panels[v].figure), panels.flip.figure),
        el('div', { class: 'vv-side' }, readoutTable(), histogramBoxes())),
      el('div', { class: 'vv-blobs' }));
    document.addEventListener('keydown', (e) => {
      if ((e.key === 'f' || e.key === 'F') && e.target.tagName !== 'INPUT') flip();
    });
    setLayout('side');
    histograms();
    blobTable();
    root.hidden = false;
    root.dataset.ready = 'true';
  }

  start().catch((e) => {
    root.hidden = false;
    root.dataset.error = String(e);
    root.replaceChildren(el('p', { text: 'The interactive viewer could not start (' + e + '); the pictures below need no script.' }));
  });
})();
