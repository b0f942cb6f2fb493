// Runs in every frame before the page's own scripts (a context init script), and again on demand where a
// document came up without it. It installs `window.__rw`, which the session calls to read the page:
//   __rw.snapshot(opts)  the page as text, one line per element a person can act on or read;
//   __rw.el(n), idOf(el) ids <-> elements, for actions;
//   __rw.take()          [window.open calls, document being left] since the last call (the settle check).
// State lives in this closure, so what the page's scripts do to globals later cannot reach it; the few
// built-ins it relies on are captured here, before any page script runs.
(() => {
  if (window.__rw) return;
  const W = window, D = document;
  const add = EventTarget.prototype.addEventListener;
  const getStyle = W.getComputedStyle.bind(W);
  const WM = WeakMap, WS = WeakSet, WR = W.WeakRef;
  const counter = {listeners: new WS(), opened: 0, leaving: false, planned: []};
  const SHORT_TIMER_MS = 50, SETTLE_CAP_MS = 150;
  const CLICK_TYPES = new Set(['click', 'mousedown', 'mouseup', 'pointerdown', 'pointerup', 'touchstart']);
  const ids = new WM();           // element -> number
  const byId = new Map();         // number -> WeakRef(element)
  let next = 1, key = '', version = 0, cache = null;

  // ---- what the settle check reads ------------------------------------------------------------
  try {
    const open = W.open;
    W.open = function (...args) { counter.opened++; return open.apply(this, args); };
    EventTarget.prototype.addEventListener = function (type, ...rest) {
      if (CLICK_TYPES.has(type) && this instanceof Element) counter.listeners.add(this);
      return add.call(this, type, ...rest);
    };
  } catch (e) { /* a page that locked these down: clickables are found by cursor and handlers only */ }
  // Work an action leaves for later: animation-frame callbacks and short timers (a handler that renders in
  // the next frame, a debounce before a request). The settle check waits for them, briefly, instead of a
  // fixed frame; longer timers are the page's own business and the network wait covers what they fetch.
  const pend = {raf: new Set(), timers: new Set()};
  const nativeTimeout = W.setTimeout.bind(W);
  try {
    const raf = W.requestAnimationFrame, caf = W.cancelAnimationFrame;
    const st = W.setTimeout, ct = W.clearTimeout;
    W.requestAnimationFrame = function (cb) {
      let id = 0;
      id = raf.call(W, (t) => { pend.raf.delete(id); return cb(t); });
      pend.raf.add(id);
      return id;
    };
    W.cancelAnimationFrame = function (id) { pend.raf.delete(id); return caf.call(W, id); };
    W.setTimeout = function (fn, delay, ...args) {
      if (typeof fn !== 'function' || !((delay | 0) <= SHORT_TIMER_MS)) return st.call(W, fn, delay, ...args);
      let id = 0;
      id = st.call(W, () => { pend.timers.delete(id); return fn(...args); }, delay);
      pend.timers.add(id);
      return id;
    };
    W.clearTimeout = function (id) { pend.timers.delete(id); return ct.call(W, id); };
  } catch (e) { /* locked down: the settle check waits one frame instead */ }
  add.call(W, 'beforeunload', () => { counter.leaving = true; });
  const plan = (x) => { if (counter.planned.length < 64) counter.planned.push(x); else counter.leaving = true; };
  // A form submission or a link click plans its navigation in a task of its own, which a busy renderer
  // may run after the settle check has answered; so the check also reads the events that plan one.
  // Which of them were cancelled is only known once their dispatch is over, so the event is kept.
  add.call(W, 'submit', (e) => {
    const f = e.target, s = e.submitter;
    const method = ((s && s.getAttribute('formmethod')) || f.getAttribute('method') || '').toLowerCase();
    const target = ((s && s.getAttribute('formtarget')) || f.getAttribute('target') || '').toLowerCase();
    if (method !== 'dialog' && (target === '' || target === '_self' || target === '_top')) plan(e);
  }, true);
  add.call(W, 'click', (e) => {
    if (e.button !== 0 || e.ctrlKey || e.metaKey || e.shiftKey || e.altKey) return;
    const a = e.composedPath().find(n => n instanceof Element && n.matches('a[href], area[href]'));
    if (!a || a.hasAttribute('download')) return;
    const target = (a.getAttribute('target') || '').toLowerCase();
    if (target !== '' && target !== '_self' && target !== '_top' && target !== '_parent') {
      // a link to another window: a tab is coming, once the click goes uncancelled
      plan({tab: true, event: e});
      return;
    }
    let u;
    try { u = new URL(a.href, location.href); } catch (err) { return; }
    if (!/^https?:$/.test(u.protocol)) return;
    if (u.hash && u.href.split('#')[0] === location.href.split('#')[0]) return;  // same document
    plan(e);
  }, true);

  // ---- the dirty flag: anything that can change what the text shows bumps the version ---------------
  // The first change after a read is also told to the session (a binding it exposes before this script
  // runs), so it can answer an observe of an unchanged page without asking: one message per change period.
  const told = W.__rwChanged;
  let notified = false;
  const bump = () => {
    version++;
    if (!notified && typeof told === 'function') {
      notified = true;
      try { told(version); } catch (e) { /* the session is gone: nothing to tell */ }
    }
  };
  const observer = new MutationObserver(bump);
  const watch = () => {
    observer.observe(D, {subtree: true, childList: true, attributes: true, characterData: true});
  };
  if (D.documentElement) watch(); else add.call(D, 'readystatechange', watch, {once: true});
  for (const t of ['input', 'change', 'reset', 'focusin', 'focusout', 'toggle', 'transitionend', 'animationend',
                   'hashchange', 'popstate', 'resize', 'mouseover', 'mouseout', 'load', 'pageshow']) {
    add.call(W, t, bump, true);
  }

  // ---- roles ----------------------------------------------------------------------------------
  const ARIA_ROLES = new Set(('alert alertdialog application article banner button cell checkbox columnheader ' +
    'combobox complementary contentinfo definition dialog directory document feed figure form grid gridcell ' +
    'group heading img link list listbox listitem log main marquee math menu menubar menuitem ' +
    'menuitemcheckbox menuitemradio meter navigation note option progressbar radio radiogroup region row ' +
    'rowgroup rowheader scrollbar search searchbox separator slider spinbutton status switch tab table ' +
    'tablist tabpanel term textbox timer toolbar tooltip tree treegrid treeitem').split(' '));
  // roles a person acts on: always a line, named from their content where the page gives no label
  const WIDGET = new Set(['link', 'button', 'checkbox', 'radio', 'switch', 'tab', 'menuitem', 'menuitemcheckbox',
    'menuitemradio', 'option', 'treeitem', 'textbox', 'searchbox', 'combobox', 'listbox', 'slider', 'spinbutton',
    'Date', 'DateTime', 'InputTime', 'clickable', 'scrollbar']);
  const FROM_CONTENT = new Set(['link', 'button', 'checkbox', 'radio', 'switch', 'tab', 'menuitem',
    'menuitemcheckbox', 'menuitemradio', 'option', 'treeitem', 'heading', 'cell', 'gridcell', 'columnheader',
    'rowheader', 'tooltip', 'clickable', 'status', 'alert']);
  // parts of a page that start a section of it: a line even without a name (the reader uses them as borders)
  const SECTION = new Set(['banner', 'main', 'navigation', 'contentinfo', 'complementary', 'search',
    'article', 'dialog', 'alertdialog']);
  // containers worth a line only when the page names them
  const NAMED_ONLY = new Set(['heading', 'alert', 'status', 'form', 'region', 'group', 'list', 'table', 'grid', 'treegrid', 'tablist', 'menu', 'menubar',
    'toolbar', 'radiogroup', 'tree', 'figure', 'img', 'tabpanel', 'listbox', 'feed', 'log', 'note', 'timer',
    'meter', 'progressbar', 'math', 'document', 'application', 'gridcell', 'cell', 'columnheader', 'rowheader']);
  const INLINE = new Set(['A', 'ABBR', 'B', 'BDI', 'BDO', 'CITE', 'CODE', 'DATA', 'DFN', 'EM', 'FONT', 'I', 'KBD',
    'LABEL', 'MARK', 'Q', 'S', 'SAMP', 'SMALL', 'SPAN', 'STRONG', 'SUB', 'SUP', 'TIME', 'U', 'VAR', 'WBR', 'IMG',
    'BUTTON', 'INPUT', 'SELECT', 'TEXTAREA', 'OUTPUT', 'METER', 'PROGRESS', 'TD', 'TH', 'SVG', 'svg', 'INS', 'DEL']);
  const SKIP = new Set(['SCRIPT', 'STYLE', 'TEMPLATE', 'NOSCRIPT', 'HEAD', 'META', 'LINK', 'TITLE', 'BASE']);
  const INPUT_ROLE = {button: 'button', submit: 'button', reset: 'button', image: 'button', file: 'button',
    color: 'button', checkbox: 'checkbox', radio: 'radio', range: 'slider', number: 'spinbutton',
    search: 'searchbox', date: 'Date', 'datetime-local': 'DateTime', time: 'InputTime'};

  function explicitRole(el) {
    const r = el.getAttribute('role');
    if (!r) return null;
    for (const t of r.trim().toLowerCase().split(/\s+/)) {
      if (t === 'none' || t === 'presentation') return 'none';
      if (ARIA_ROLES.has(t)) return t;
    }
    return null;
  }

  function sectioned(el) {  // header/footer are page landmarks only outside articles and sections
    return !!el.parentElement && !!el.parentElement.closest('article, aside, main, nav, section');
  }

  function implicitRole(el, tag) {
    switch (tag) {
      case 'A': case 'AREA': return el.hasAttribute('href') ? 'link' : null;
      case 'BUTTON': case 'SUMMARY': return 'button';
      case 'INPUT': {
        const t = (el.getAttribute('type') || 'text').toLowerCase();
        if (t === 'hidden') return 'hidden';
        if (INPUT_ROLE[t]) return el.hasAttribute('list') && t === 'search' ? 'combobox' : INPUT_ROLE[t];
        return el.hasAttribute('list') ? 'combobox' : 'textbox';
      }
      case 'TEXTAREA': return 'textbox';
      case 'SELECT': return el.multiple || el.size > 1 ? 'listbox' : 'combobox';
      case 'OPTION': return 'option';
      case 'H1': case 'H2': case 'H3': case 'H4': case 'H5': case 'H6': return 'heading';
      case 'NAV': return 'navigation';
      case 'MAIN': return 'main';
      case 'ASIDE': return 'complementary';
      case 'HEADER': return sectioned(el) ? null : 'banner';
      case 'FOOTER': return sectioned(el) ? null : 'contentinfo';
      case 'SECTION': return (el.hasAttribute('aria-label') || el.hasAttribute('aria-labelledby')) ? 'region' : null;
      case 'FORM': return 'form';
      case 'SEARCH': return 'search';
      case 'ARTICLE': return 'article';
      case 'DIALOG': return 'dialog';
      case 'IMG': return el.getAttribute('alt') === '' ? 'none' : 'img';
      case 'FIGURE': return 'figure';
      case 'TABLE': return 'table';
      case 'UL': case 'OL': case 'MENU': return 'list';
      case 'FIELDSET': case 'DETAILS': case 'OPTGROUP': return 'group';
      case 'PROGRESS': return 'progressbar';
      case 'METER': return 'meter';
      case 'OUTPUT': return 'status';
      case 'IFRAME': case 'FRAME': return 'Iframe';
      default: return null;
    }
  }

  // ---- names, text and states ---------------------------------------------------------------------
  const one = (s) => String(s == null ? '' : s).replace(/\s+/g, ' ').trim();
  const cap = (s, n) => s.length <= n ? s : s.slice(0, n - 1) + '…';

  function hidden(el, st) {
    return st.display === 'none' || el.getAttribute('aria-hidden') === 'true' ||
      st.visibility === 'hidden' || st.visibility === 'collapse' || st.contentVisibility === 'hidden';
  }

  // The text a person reads inside `el` (labels of parts that have them, alt text, control values),
  // stopping once `limit` characters are gathered.
  function textOf(el, limit, skipSelf, leaveOut) {
    const out = [];
    let size = 0;
    const visit = (n) => {
      if (size > limit) return;
      if (n.nodeType === 3) { out.push(n.data); size += n.data.length; return; }
      if (n.nodeType !== 1 || SKIP.has(n.tagName) || n === leaveOut) return;
      if (n !== el) {
        if (hidden(n, getStyle(n))) return;
        const label = n.getAttribute('aria-label');
        if (label && label.trim()) { out.push(' ' + label + ' '); size += label.length; return; }
        const tag = n.tagName;
        if (tag === 'IMG' || (tag === 'INPUT' && n.type === 'image')) { out.push(' ' + (n.alt || '') + ' '); return; }
        if (tag === 'INPUT' || tag === 'TEXTAREA') {
          if (!['checkbox', 'radio', 'hidden', 'file'].includes(n.type)) out.push(' ' + n.value + ' ');
          return;
        }
        if (tag === 'SELECT') { const o = n.selectedOptions[0]; if (o) out.push(' ' + o.label + ' '); return; }
      }
      const block = n.nodeType === 1 && !INLINE.has(n.tagName);
      if (block) out.push(' ');
      const kids = n.shadowRoot ? n.shadowRoot.childNodes
        : n.tagName === 'SLOT' && n.assignedNodes({flatten: true}).length ? n.assignedNodes({flatten: true}) : n.childNodes;
      for (const c of kids) visit(c);
      if (block) out.push(' ');
    };
    if (skipSelf) { for (const c of el.childNodes) visit(c); } else visit(el);
    return one(out.join(''));
  }

  function byIds(el, attr) {
    const v = el.getAttribute(attr);
    if (!v) return null;
    const root = el.getRootNode();
    const parts = v.trim().split(/\s+/).map(i => (root.getElementById ? root.getElementById(i) : D.getElementById(i)))
      .filter(Boolean).map(x => textOf(x, 400, false));
    return parts.length ? one(parts.join(' ')) : null;
  }

  function nameOf(el, role, tag) {
    const lb = byIds(el, 'aria-labelledby');
    if (lb) return [lb, true];
    const al = el.getAttribute('aria-label');
    if (al && al.trim()) return [one(al), true];
    if (tag === 'INPUT' || tag === 'TEXTAREA' || tag === 'SELECT' || tag === 'METER' || tag === 'PROGRESS' ||
        tag === 'OUTPUT') {
      const t = (el.type || '').toLowerCase();
      if (tag === 'INPUT' && (t === 'submit' || t === 'reset' || t === 'button')) {
        return [one(el.value || (t === 'submit' ? 'Submit' : t === 'reset' ? 'Reset' : '')), true];
      }
      if (tag === 'INPUT' && t === 'image') return [one(el.alt || el.value || 'Submit'), true];
      const labels = el.labels ? Array.from(el.labels).map(l => textOf(l, 300, false, el)).filter(Boolean) : [];
      if (labels.length) return [one(labels.join(' ')), true];
      return [one(el.getAttribute('title') || el.getAttribute('placeholder') || ''), true];
    }
    if (tag === 'IMG' || tag === 'AREA') return [one(el.getAttribute('alt') || el.getAttribute('title') || ''), true];
    if (tag === 'FIELDSET') {
      const lg = el.querySelector(':scope > legend');
      return [lg ? textOf(lg, 300, false) : '', true];
    }
    if (tag === 'TABLE') {
      const c = el.caption;
      return [c ? textOf(c, 300, false) : '', true];
    }
    if (tag === 'OPTION') return [one(el.label || el.text), true];
    if (tag === 'IFRAME' || tag === 'FRAME') return [one(el.getAttribute('title') || el.getAttribute('name') || ''), true];
    if (FROM_CONTENT.has(role)) {
      const t = textOf(el, NAME_CAP + 1, true);
      if (t) return [t, t.length <= NAME_CAP];
    }
    return [one(el.getAttribute('title') || ''), true];
  }

  const TRI = new Set(['true', 'false', 'mixed']);
  const CURRENT = new Set(['page', 'step', 'location', 'date', 'time', 'true']);
  const CHECKABLE = new Set(['checkbox', 'radio', 'switch', 'menuitemcheckbox', 'menuitemradio']);
  const VALUED = new Set(['textbox', 'searchbox', 'combobox', 'spinbutton', 'slider', 'Date', 'DateTime',
    'InputTime', 'listbox', 'meter', 'progressbar']);

  function shortUrl(href) {
    try {
      const u = new URL(href, location.href);
      if (u.origin === location.origin) {
        if (u.hash && u.pathname === location.pathname && u.search === location.search) return u.hash;
        return (u.pathname || '/') + u.search + u.hash;
      }
      return u.href;
    } catch (e) { return href; }
  }

  function props(el, role, tag, focused) {
    const out = [];
    const aria = (a) => { const v = el.getAttribute(a); return v == null ? null : v.trim().toLowerCase(); };
    if (VALUED.has(role)) {
      let v = null;
      if (tag === 'SELECT') { const o = el.selectedOptions; v = o && o.length ? Array.from(o).map(x => x.label).join(', ') : ''; }
      else if (tag === 'INPUT' || tag === 'TEXTAREA') v = el.type === 'password' ? '•'.repeat(el.value.length) : el.value;
      else if (tag === 'METER' || tag === 'PROGRESS') v = String(el.value);
      else v = el.getAttribute('aria-valuenow') || (role === 'combobox' || role === 'textbox' ? textOf(el, 200, true) : null);
      if (v) out.push('value: ' + cap(one(v), 200));
      const vt = el.getAttribute('aria-valuetext');
      if (vt && one(vt) !== one(v)) out.push('valuetext: ' + cap(one(vt), 80));
    }
    let checked = aria('aria-checked');
    if (tag === 'INPUT' && (el.type === 'checkbox' || el.type === 'radio')) {
      checked = el.indeterminate ? 'mixed' : String(el.checked);
    }
    if (checked != null && TRI.has(checked)) out.push('checked: ' + checked);
    else if (CHECKABLE.has(role)) out.push('checked: false');
    const pressed = aria('aria-pressed');
    if (pressed != null && TRI.has(pressed)) out.push('pressed: ' + pressed);
    let expanded = aria('aria-expanded');
    if (expanded == null && tag === 'SUMMARY' && el.parentElement && el.parentElement.tagName === 'DETAILS') {
      expanded = String(el.parentElement.open);
    }
    if (expanded === 'true' || expanded === 'false') out.push('expanded: ' + expanded);
    const cur = aria('aria-current');
    if (cur != null && cur !== '' && cur !== 'false') out.push('current: ' + (CURRENT.has(cur) ? cur : 'true'));
    const disabled = aria('aria-disabled') === 'true' || (typeof el.matches === 'function' && el.matches(':disabled'));
    if (disabled) out.push('disabled: true');
    if (el.required || aria('aria-required') === 'true') out.push('required: true');
    if (focused) out.push('focused: true');
    if ((el.readOnly && (tag === 'INPUT' || tag === 'TEXTAREA')) || aria('aria-readonly') === 'true') out.push('readonly: true');
    const selected = tag === 'OPTION' ? el.selected : aria('aria-selected') === 'true';
    if (selected) out.push('selected: true');
    if ((tag === 'DIALOG' && el.matches(':modal')) || aria('aria-modal') === 'true') out.push('modal: true');
    if (aria('aria-busy') === 'true') out.push('busy: true');
    const inv = aria('aria-invalid');
    if (inv != null && inv !== 'false' && inv !== '') out.push('invalid: true');
    if (role === 'link' && el.href) out.push('url: ' + cap(one(shortUrl(el.href)), 200));
    return out;
  }

  function idOf(el) {
    let n = ids.get(el);
    if (n === undefined) {
      n = next++;
      ids.set(el, n);
      byId.set(n, WR ? new WR(el) : {deref: () => el});
    }
    return n;
  }

  function el(n) {
    const ref = byId.get(n);
    const e = ref && ref.deref();
    if (!e || !e.isConnected) { byId.delete(n); return null; }
    return e;
  }

  // ---- the walk -------------------------------------------------------------------------------
  const NAME_CAP = 300, CLICK_CAP = 100, TEXT_CAP = 600;
  const SEP = '\u0001', SEPS = /[\s\u0001]*\u0001[\s\u0001]*/g;

  function snapshot(opts) {
    notified = false;  // what changes from here on is told again
    const o = opts || {};
    const kids = [];         // child windows read in this pass (their versions make the stamp)
    const lines = [];
    let prevName = '';
    const pre = key ? key + '.' : '';
    const active = D.activeElement;
    let buf = [], bufId = null;

    const used = new Set();
    const emit = (n, role, name, ps) => {
      used.add(n);
      lines.push('[' + pre + n + '] [' + role + '] [' + name + ']' + (ps.length ? ' [' + ps.join(', ') + ']' : ''));
      prevName = name;
    };
    const flush = (ctxName, dropIf) => {
      if (!buf.length) return;
      // two elements the page set side by side with no space between read as one word unless parted
      const t = cap(one(buf.join('').replace(SEPS, (m) => /\s/.test(m.replace(/\u0001/g, '')) ? ' ' : ' \u00b7 ')
        .replace(/^[\s\u00b7]+|[\s\u00b7]+$/g, '')), TEXT_CAP);
      const first = bufId;
      buf = []; bufId = null;
      if (!t || t === ctxName || t === prevName || t === dropIf) return;
      // the text's element stands for it, unless that element has a line of its own already
      const owner = first.parentElement;
      let id = owner ? idOf(owner) : idOf(first);
      if (used.has(id)) id = idOf(first);
      emit(id, 'StaticText', t, []);
    };

    // ctx: {name: the enclosing line's name, quiet: text already said by the enclosing name, click: inside
    // an element that is clickable by role (its descendants are not clickables of their own), ptr: the
    // parent's cursor was pointer}
    const walk = (node, ctx) => {
      if (node.nodeType === 1 && node.shadowRoot) node = node.shadowRoot;  // what renders is the shadow tree
      if (node.nodeType === 1 && node.tagName === 'DETAILS' && !node.open) {
        for (let c = node.firstElementChild; c; c = c.nextElementSibling) if (c.tagName === 'SUMMARY') visit(c, ctx);
        return;
      }
      for (let c = node.firstChild; c; c = c.nextSibling) visit(c, ctx);
    };
    const visit = (n, ctx) => {
      if (n.nodeType === 3) {
        if (!ctx.quiet && n.data) {
          if (!buf.length) bufId = n;
          buf.push(n.data);
        }
        return;
      }
      if (n.nodeType !== 1) return;
      const tag = n.tagName;
      if (SKIP.has(tag)) return;
      if (tag === 'SLOT') {
        const got = n.assignedNodes({flatten: true});
        if (got.length) { for (const c of got) visit(c, ctx); } else walk(n, ctx);
        return;
      }
      const st = getStyle(n);
      if (hidden(n, st)) return;
      let role = explicitRole(n);
      if (role === null || (role === 'none' && n.hasAttribute('tabindex'))) role = implicitRole(n, tag);
      if (role === 'hidden') return;
      if (role === 'none') role = null;
      const pointer = st.cursor === 'pointer';
      if (role === null && o.clickables && !ctx.click && tag !== 'LABEL' && tag !== 'BODY' && tag !== 'HTML' &&
          (counter.listeners.has(n) || n.onclick || n.onmousedown || n.onpointerdown || (pointer && !ctx.ptr))) {
        role = 'clickable';
      }
      let line = false, name = '', full = true;
      if (role) {
        [name, full] = nameOf(n, role, tag);
        name = cap(name, role === 'clickable' ? CLICK_CAP : NAME_CAP);
        if (role === 'clickable') full = false;  // its text stays in lines of its own past the cap
        if (WIDGET.has(role) || SECTION.has(role) || role === 'Iframe') line = role !== 'clickable' || !!name;
        else if (NAMED_ONLY.has(role)) line = !!name && !(role === 'img' && ctx.quiet);
        // a cell says something of its own only through a label or a state; its text is read as text
        if ((role === 'gridcell' || role === 'cell' || role === 'columnheader' || role === 'rowheader') &&
            !n.hasAttribute('aria-label') && !n.hasAttribute('aria-selected')) line = false;
      }
      const block = !INLINE.has(tag) && st.display !== 'inline' && st.display !== 'contents';
      const sep = tag === 'TD' || tag === 'TH' || tag === 'BR' || tag === 'IMG';
      if (line) {
        flush(ctx.name, name);
        const ps = props(n, role, tag, n === active && n !== D.body && role !== 'Iframe');
        emit(idOf(n), role, name, ps);
        if (role === 'Iframe') { frame(n); return; }
        if (tag === 'TEXTAREA' || tag === 'INPUT' || tag === 'IMG' || role === 'slider') return;
        const own = WIDGET.has(role);
        const inner = {name, quiet: ctx.quiet || (full && FROM_CONTENT.has(role)) || tag === 'SELECT',
                       click: ctx.click || own, ptr: pointer};
        const at = lines.length;
        walk(n, inner);
        flush(name);
        // a heading that is one link (a result's title) says nothing its link does not: one line
        if (role === 'heading' && lines.length === at + 1 && / \[(link|button)\] \[/.test(lines[at]) &&
            lines[at].includes('] [' + name + ']')) lines.splice(at - 1, 1);
        return;
      }
      if (block) flush(ctx.name);
      else if (buf.length && (sep || (n.previousSibling && n.previousSibling.nodeType === 1))) buf.push(SEP);
      walk(n, {name: ctx.name, quiet: ctx.quiet, click: ctx.click || (role !== null && WIDGET.has(role)), ptr: pointer});
      if (block) flush(ctx.name);
      else if (buf.length && (sep || (n.nextSibling && n.nextSibling.nodeType === 1))) buf.push(SEP);
    };

    const frame = (f) => {
      let w = null;
      try { w = f.contentWindow && f.contentDocument ? f.contentWindow : null; } catch (e) { w = null; }
      const rw = w && w.__rw;
      if (!rw || !rw.key()) { lines.push('\u0000' + pre + idOf(f)); return; }  // read apart, stitched in
      const sub = rw.snapshot(Object.assign({}, o, {inner: true}));
      kids.push(rw);
      for (const l of sub.lines) lines.push(l);
      for (const k of sub.kids) kids.push(k);
    };

    const root = D.documentElement;
    if (root) {
      emit(idOf(root), 'RootWebArea', cap(one(D.title), NAME_CAP), []);
      const body = D.body || root;
      walk(body, {name: '', quiet: false, click: false, ptr: false});
      flush('');
    }
    return {lines, kids};
  }

  function stamp(kids) {
    return version + ':' + kids.map(k => k.key() + '=' + k.version()).join(',');
  }

  // The frame's text (with same-origin frames inside it); with `since` equal to the last answer's stamp and
  // the same options, only {same: true}: nothing that shows has changed since.
  function read(opts) {
    const o = opts || {};
    const optKey = o.clickables ? 'c' : '-';
    if (observer.takeRecords().length) version++;
    if (cache && o.since && cache.stamp === o.since && cache.optKey === optKey && stamp(cache.kids) === cache.stamp) {
      notified = false;
      return {same: true, stamp: cache.stamp, url: location.href, title: D.title, push: typeof told === 'function'};
    }
    const snap = snapshot(o);
    const s = stamp(snap.kids);
    cache = {stamp: s, optKey, kids: snap.kids};
    return {same: false, stamp: s, url: location.href, title: D.title, text: snap.lines.join('\n'),
            push: typeof told === 'function'};
  }

  Object.defineProperty(W, '__rw', {value: Object.freeze({
    read, snapshot, el, idOf,
    key: () => key,
    setKey: (k) => { if (k !== key) { key = k; cache = null; } return key; },
    version: () => version,
    // Where a person would click `el`, if nothing stands in the way: {x, y} in its frame's viewport
    // (scrolled into view first), or {why} when Playwright's own waits should handle it (disabled, no box,
    // moving, covered). `focus`: also focus it and select its text, so typing replaces what it holds.
    aim: (el, focus) => {
      if (!el || !el.isConnected) return {why: 'gone'};
      const doc = el.ownerDocument, win = doc.defaultView;
      if (el.matches(':disabled') || el.getAttribute('aria-disabled') === 'true') return {why: 'disabled'};
      let r = el.getBoundingClientRect();
      if (!(r.width > 0 && r.height > 0)) return {why: 'no box'};
      const inView = (q) => q.left + q.width / 2 >= 0 && q.top + q.height / 2 >= 0 &&
        q.left + q.width / 2 < win.innerWidth && q.top + q.height / 2 < win.innerHeight;
      if (!inView(r)) { el.scrollIntoView({block: 'center', inline: 'center', behavior: 'instant'}); r = el.getBoundingClientRect(); }
      if (!inView(r)) return {why: 'out of view'};
      for (let a = el; a; a = a.parentElement) {
        if (a.getAnimations().some(x => x.playState === 'running')) return {why: 'moving'};
      }
      const x = r.left + r.width / 2, y = r.top + r.height / 2;
      const root = el.getRootNode();
      let hit = (root.elementFromPoint ? root : doc).elementFromPoint(x, y);
      if (!hit || !(hit === el || el.contains(hit) || (hit.shadowRoot && hit.contains(el)) ||
                    (el.tagName === 'INPUT' && hit.tagName === 'LABEL' && hit.control === el))) return {why: 'covered'};
      if (focus) {
        el.focus();
        if (el.isContentEditable) { const sel = win.getSelection(); sel.selectAllChildren(el); }
        else if (typeof el.select === 'function') el.select();
        else return {why: 'not selectable'};
      }
      return {x, y};
    },
    // The element an id names, for an action: a text node stands for its element, a label for its control.
    // With `pick`, an option of a <select> is chosen here, as the browser does when a person picks it from the
    // list (clicking the <option> element itself does nothing): the answer is then 'selected' (or 'disabled').
    target: (n, pick) => {
      let e = el(n);
      if (e && e.nodeType !== 1) e = e.parentElement;
      if (e && e.tagName === 'LABEL' && e.control) e = e.control;
      const sel = e && e.tagName === 'OPTION' ? e.closest('select') : null;
      if (pick && sel) {
        if (sel.disabled || e.disabled) return 'disabled';
        if (sel.multiple) e.selected = !e.selected; else sel.value = e.value;
        sel.dispatchEvent(new Event('input', {bubbles: true}));
        sel.dispatchEvent(new Event('change', {bubbles: true}));
        return 'selected';
      }
      return e;
    },
    // what kind of element it is, for typing, and how it takes text (`entry`): 'keys' (typed key by key),
    // 'list' (a <select>), 'date' (a date or time input), 'password' or 'locked' (disabled, read-only: both
    // refused), 'none' (not editable). The one place this rule is written; `o.notText` and `o.dates` are the
    // input types execute.py names.
    describe: (e, o) => {
      const t = (e.getAttribute('type') || '').toLowerCase();
      const info = {tag: e.tagName, type: t, editable: !!e.isContentEditable, disabled: !!e.disabled,
                    readonly: !!e.readOnly, autocomplete: (e.getAttribute('autocomplete') || '').toLowerCase(),
                    options: e.tagName === 'SELECT' ? Array.from(e.options).map(x => [x.label, x.value]) : null};
      const date = info.tag === 'INPUT' && ((o && o.dates) || []).includes(t);
      if (t === 'password' || info.autocomplete === 'current-password' || info.autocomplete === 'new-password') {
        info.entry = 'password';
      } else if (info.disabled || info.readonly) info.entry = 'locked';
      else if (info.tag === 'SELECT') info.entry = 'list';
      else if (date) info.entry = 'date';
      else if (info.tag === 'TEXTAREA' || info.editable ||
               (info.tag === 'INPUT' && !((o && o.notText) || []).includes(t))) info.entry = 'keys';
      else info.entry = 'none';
      return info;
    },
    // An action's element and its aim in one call (no handle leaves the page): 'gone' (no such element),
    // 'selected' / 'disabled' (an option, see target), else {info?, x?, y?, why?} as aim answers.
    // `o`: {pick, info, focus, notText, dates}; with `focus`, only an element typed into key by key is
    // aimed at and focused.
    point: (n, o) => {
      const e = W.__rw.target(n, !!o.pick);
      if (!e || typeof e === 'string') return e || 'gone';
      const info = o.info || o.focus ? W.__rw.describe(e, o) : null;  // a click or hover needs none
      const out = o.info ? {info} : {};
      if (o.focus && info.entry !== 'keys') return Object.assign(out, {why: 'not typed key by key'});
      return Object.assign(out, W.__rw.aim(e, !!o.focus));
    },
    // resolves with take() once no frame callback or short timer is pending (or SETTLE_CAP_MS passed)
    settled: () => new Promise((r) => {
      const t0 = performance.now();
      const tick = () => {
        if ((!pend.raf.size && !pend.timers.size) || performance.now() - t0 > SETTLE_CAP_MS) r(W.__rw.take());
        else nativeTimeout(tick, 4);
      };
      nativeTimeout(tick, 0);
    }),
    take: () => {
      const live = counter.planned.filter(p => !(p.tab ? p.event : p).defaultPrevented);
      const n = counter.opened + live.filter(p => p.tab).length;
      const leaving = counter.leaving || live.some(p => !p.tab);
      counter.opened = 0; counter.leaving = false; counter.planned = [];
      return [n, leaving];
    },
  }), enumerable: false, configurable: false, writable: false});
})();
