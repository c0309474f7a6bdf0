/* The plots (uPlot, loaded as a classic script: the global uPlot): one
 * instance per plot name, drawn with unit-carrying axes and series, each
 * with its "Table" view of the plotted numbers and its accessible name. */
import {eng, ticks, logTicks} from './format.js';
import {$, setHead} from './view-cards.js';

export const COLORS = {
    stick: '#1f5fbf', slip: '#d9480f', none: '#6b6b6b', y2: '#2b8a3e', stroke: '#862e9c',
    force: '#8a5a00', acc: '#0b7285', mu: '#7048e8', target: '#c92a2a', exact: '#111',
};
/* Curves of several designs: colour and line style both differ. */
const PALETTE = ['#1f5fbf', '#d9480f', '#2b8a3e', '#862e9c', '#0b7285', '#8a5a00', '#c2255c', '#495057'];
const DASHES = [[], [8, 4], [2, 3], [12, 3, 2, 3], [4, 4], [1, 2], [16, 4], [6, 2, 2, 2]];
/* Each plot's series of a design or pin I. */
export const curveStyle = (i) => ({stroke: PALETTE[i % PALETTE.length], dash: DASHES[i % DASHES.length]});

export const plots = {};          /* uPlot instances by name */
const drawn = {};                 /* the arguments of each plot's last draw */
export const showValue = (v, unit) => eng(v, unit);

function plotWidth(el) { return printing ? PRINT_WIDTH : Math.max(240, el.clientWidth); }
function plotHeight() { return window.innerWidth < 600 ? 240 : 300; }

/* A vertical axis's width from its longest tick label, measured in the
 * axis's font, so that its title never overlaps its ticks (a phone's
 * "54.7 mm/s²"); the title has its own room beside (labelSize). */
const ruler = document.createElement('canvas').getContext('2d');
function tickRoom(u, values, axisIdx) {
    const ax = u.axes[axisIdx];
    if (!values) return 40;
    ruler.font = ax.font[0];
    const widest = Math.max(0, ...values.map((v) => ruler.measureText(v == null ? '' : String(v)).width)) / devicePixelRatio;
    return Math.ceil(ax.ticks.size + ax.gap + widest + 4);
}
/* On a phone a vertical axis goes without its title, which would take
 * the plot's room: its ticks carry the unit, the legend names each curve. */
const yTitle = (label) => (window.innerWidth < 600 ? null : label);
/* An axis whose ticks carry the unit with a prefix (10 µm, 20 µm) and
 * never repeat. */
function axis(label, unit, extra) {
    return Object.assign({
        label, size: tickRoom, labelSize: 22,
        values: (u, splits, axisIdx, space, step) => {
            const scale = u.scales[u.axes[axisIdx].scale];
            return scale.distr === 3 ? logTicks(splits, unit) : ticks(splits, step, unit);
        },
    }, extra || {});
}

/* Replaces the plot NAME with new series and data.  SERIES entries
 * carry their unit (for the legend read-out and the table view). */
export function draw(name, x, series, data, extra) {
    drawn[name] = {x, series, data, extra};
    const el = $('plot-' + name);
    if (plots[name]) plots[name].destroy();
    const e = extra || {};
    const scales = {x: {time: false}, y: {}};
    if (e.logX) scales.x.distr = 3;
    if (e.amplitude && $('logy').checked) scales.y.distr = 3;
    else if (e.yMax) scales.y.range = (u, min, max) => [Math.min(0, min), Math.min(max, e.yMax)];
    const logY = scales.y.distr === 3;
    if (logY) data = data.map((col, j) => (j === 0 || (series[j - 1].scale || 'y') !== 'y' ? col
                                                 : col.map((y) => (y != null && y > 0 ? y : null))));
    const axes = [axis(x.label, x.unit, {size: 40}), axis(yTitle(e.yLabel || ''), e.yUnit || '')];
    for (const s of e.scales || []) {
        scales[s.key] = {};
        axes.push(axis(yTitle(s.label), s.unit, {scale: s.key, side: 1, grid: {show: false}}));
    }
    const opts = {
        width: plotWidth(el), height: plotHeight(),
        scales, axes,
        series: [{label: x.label, value: (u, v) => showValue(v, x.unit)}].concat(series.map((s) => Object.assign({
            width: 2, spanGaps: false, value: (u, v) => showValue(v, s.unit),
        }, s))),
        legend: {live: true},
    };
    if (e.hooks) opts.hooks = e.hooks;
    plots[name] = new uPlot(opts, data, el);
    el.dataset.version = String(Number(el.dataset.version || 0) + 1); /* for tests */
    el.setAttribute('role', 'img');
    el.setAttribute('aria-label', `${plotTitle(name)}` +
                    ` plot: ${series.map((s) => s.label).join(', ')} against ${x.label}; "Table" lists the values.`);
    renderDataTable(name);
    return plots[name];
}
/* A plot's title: its card's heading, and the sub-heading above it, if any. */
export function plotTitle(name) {
    const el = $('plot-' + name);
    if (el.dataset.title) return el.dataset.title;
    let head = el.previousElementSibling;
    while (head && !head.classList.contains('card-head')) head = head.previousElementSibling;
    const main = el.closest('section').querySelector('h2').textContent;
    const sub = head && head.querySelector('h3');
    return sub ? `${main}: ${sub.textContent}` : main;
}

/* "Show as table": the plotted numbers, as the legend shows them. */
export function renderDataTable(name) {
    const box = $('table-' + (name === 'simforce' ? 'sim' : name));
    if (!box || box.hidden) return;
    const parts = name === 'sim' || name === 'simforce' ? ['sim', 'simforce'] : [name];
    box.innerHTML = '';
    for (const part of parts) {
        const d = drawn[part];
        if (!d) continue;
        const wrap = document.createElement('div');
        wrap.className = 'table-wrap';
        wrap.tabIndex = 0;
        wrap.setAttribute('role', 'region');
        const table = document.createElement('table');
        const title = `${plotTitle(part)}: values of the plot`;
        wrap.setAttribute('aria-label', title);
        table.createCaption().textContent = title;
        table.createTHead();
        const body = table.createTBody();
        /* the unit once: in the cells, with their prefix (12.3 µm) */
        setHead(table, [d.x.label].concat(d.series.map((s) => s.label)));
        d.data[0].forEach((xv, i) => {
            const tr = body.insertRow();
            tr.insertCell().textContent = showValue(xv, d.x.unit);
            d.series.forEach((s, j) => { tr.insertCell().textContent = d.data[j + 1][i] == null ? '' : showValue(d.data[j + 1][i], s.unit); });
        });
        wrap.appendChild(table);
        box.appendChild(wrap);
    }
}

/* Splits ys into one array per regime (null elsewhere); each stretch is
 * carried one point into the next so that the curve stays connected. */
export function splitByRegime(ys, regime) {
    const stick = ys.map(() => null), slip = ys.map(() => null);
    for (let i = 0; i < ys.length; i++) {
        const own = regime[i] === 'stick' ? stick : slip;
        own[i] = ys[i];
        if (i + 1 < ys.length && regime[i + 1] !== regime[i]) own[i + 1] = ys[i + 1];
    }
    return {stick, slip};
}

/* A uPlot hook: a click calls ONPICK with the x under the cursor once a
 * double-click (which resets the zoom) can no longer follow; neither the
 * end of a drag-to-zoom nor a double-click picks.  The plot's data-pick
 * says how the last click ended: pending, picked or dropped. */
const DOUBLE_CLICK_MS = 400;
export function clickPicks(onPick) {
    return (u) => {
        let down = null, timer = null;
        const box = u.root.parentElement;
        u.over.addEventListener('mousedown', (e) => { down = e.clientX; });
        u.over.addEventListener('click', (e) => {
            if (down === null || Math.abs(e.clientX - down) > 3) return;
            clearTimeout(timer);
            if (e.detail > 1) { box.dataset.pick = 'dropped'; return; }
            const at = u.posToVal(e.clientX - u.over.getBoundingClientRect().left, 'x');
            box.dataset.pick = 'pending';
            timer = setTimeout(() => { box.dataset.pick = 'picked'; onPick(at); }, DOUBLE_CLICK_MS);
        });
        u.over.style.cursor = 'crosshair';
    };
}

/* The amplitude plots again, after the logarithmic axis box changed. */
export function redrawAmplitudes() {
    for (const name of ['response', 'designs', 'compare'])
        if (drawn[name]) draw(name, drawn[name].x, drawn[name].series, drawn[name].data, drawn[name].extra);
}
export function remove(name) {
    if (plots[name]) plots[name].destroy();
    delete plots[name];
    delete drawn[name];
}
/* Plots follow their card's width; in print they are drawn at the A4
 * page's width (186 mm = 703 CSS px), so that their text prints at its
 * size rather than scaled down from a wide screen. */
export const PRINT_WIDTH = 680;
let printing = false;
function fit() {
    for (const [name, u] of Object.entries(plots)) {
        const w = printing ? PRINT_WIDTH : plotWidth($('plot-' + name));
        if (Math.abs(w - u.width) > 1) u.setSize({width: w, height: printing ? 260 : plotHeight()});
    }
}
export function followWidth(container) {
    new ResizeObserver(fit).observe(container);
    const print = (on) => { printing = on; fit(); };
    matchMedia('print').addEventListener('change', (e) => print(e.matches));
    addEventListener('beforeprint', () => print(true));
    addEventListener('afterprint', () => print(false));
}
