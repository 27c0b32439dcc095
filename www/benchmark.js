// The in-page benchmark: runs the speed-and-accuracy matrix on the live backend (the same
// matrix and scoring as `make bench`, in wasm), with a progress bar, then shows the chart
// (drawn by the same plotters code as the native SVG), the paper's Table 3 beside our
// figures, and offers the JSON and CSV for download.
//
//   const bench = mountBenchmark(container, { video, backend, onStart, onEnd, resultsIn, onDone });
//   const results = await bench.run({ quick: true });

import { errorText } from './video-reflection.js';
// The lab's own module (make web-lab): the benchmark, the ground truth and the chart, which
// the component does not ship.
import initLab, { benchmarkTable, drawBenchmarkChart, runBenchmark } from './lab-pkg/video_reflection_lab.js';

let labReady = null;

/** A 95% interval `[low, high]` as text. */
const interval = ([low, high]) => `${low.toFixed(2)}-${high.toFixed(2)}`;

/** Loads the lab's wasm module once. */
function loadLab() {
  labReady ??= initLab({ module_or_path: new URL('./lab-pkg/video_reflection_lab_bg.wasm', import.meta.url) });
  return labReady;
}

let chartIds = 0;

function el(tag, props = {}, text) {
  const node = Object.assign(document.createElement(tag), props);
  if (text !== undefined) node.textContent = text;
  return node;
}

/** Renders the Markdown table benchmarkTable gives as an HTML table. */
function markdownTable(markdown) {
  const rows = markdown.trim().split('\n').filter((line) => !/^\|[-| ]+\|$/.test(line));
  const table = el('table', { className: 'bench-table' });
  rows.forEach((line, i) => {
    const tr = table.insertRow();
    for (const cell of line.split('|').slice(1, -1)) {
      tr.append(el(i === 0 ? 'th' : 'td', {}, cell.trim()));
    }
  });
  return table;
}

function download(name, type, text) {
  const link = el('a', { href: URL.createObjectURL(new Blob([text], { type })), download: name }, `Download ${name}`);
  return link;
}

/**
 * `resultsIn`: where the chart and table go (default: under the button); `onDone(result)`
 * runs after they are shown.
 */
export function mountBenchmark(container, { video = null, backend, onStart, onEnd, resultsIn, onDone } = {}) {
  const box = el('section', { className: 'benchmark' });
  box.setAttribute('aria-label', 'Benchmark');
  const preset = el('select', { id: 'bench-preset' });
  preset.append(el('option', { value: 'quick' }, 'Quick: 1280x1024, 2 complexities'));
  preset.append(el('option', { value: 'full' }, 'Full: 4 resolutions, 3 complexities'));
  const presetLabel = el('label', { htmlFor: 'bench-preset' }, 'Benchmark cells ');
  const button = el('button', { type: 'button', id: 'bench-run' }, 'Run benchmark');
  const progress = el('progress', { max: 1, value: 0, hidden: true });
  progress.setAttribute('aria-label', 'Benchmark progress');
  const status = el('p', { className: 'bench-status' });
  status.setAttribute('role', 'status');
  const results = el('div', { className: 'bench-results' });
  box.append(presetLabel, preset, button, progress, status);
  (resultsIn || box).append(results);
  container.append(box);

  async function run({ quick = preset.value === 'quick', frames = 100 } = {}) {
    button.disabled = true;
    progress.hidden = false;
    progress.value = 0;
    results.replaceChildren();
    status.textContent = 'Starting…';
    onStart?.();
    try {
      await loadLab();
      const result = await runBenchmark(video, { backend, quick, frames }, (fraction, label) => {
        progress.value = fraction;
        status.textContent = `${Math.round(fraction * 100)}%: ${label}`;
      });
      progress.value = 1;
      const s = result.summary;
      status.textContent =
        `Done on ${result.machine.backend}: geometric/stencil throughput ≥ ${s.geometric_over_stencil_throughput_min.toFixed(2)} ` +
        `(95% interval ${interval(s.geometric_over_stencil_throughput_min_ci95)}), ` +
        `geometric/none frame time ≤ ${s.geometric_over_none_frame_time_max.toFixed(2)} (${interval(s.geometric_over_none_frame_time_max_ci95)}). ` +
        'Software rendering: compare the methods with each other.';
      const canvas = el('canvas', { id: `bench-chart-${(chartIds += 1)}`, width: 1400, height: 760, className: 'bench-chart' });
      canvas.setAttribute('role', 'img');
      canvas.setAttribute('aria-label', 'Chart: per view and scene complexity, each method\'s frame time relative to none in the same cell, with its 95% interval, against its error over the reflected screen');
      results.append(canvas);
      drawBenchmarkChart(canvas.id, result);
      results.append(markdownTable(benchmarkTable(result)));
      const links = el('p');
      links.append(download('benchmark.json', 'application/json', JSON.stringify(result, null, 2)), ' ', download('benchmark.csv', 'text/csv', result.csv));
      results.append(links);
      window.benchmarkResult = result;
      onDone?.(result);
      return result;
    } catch (err) {
      status.textContent = `The benchmark failed: ${errorText(err)}`;
      window.benchmarkError = errorText(err);
      throw err;
    } finally {
      button.disabled = false;
      onEnd?.();
    }
  }

  button.addEventListener('click', () => run().catch(() => {}));
  return { run, element: box };
}
