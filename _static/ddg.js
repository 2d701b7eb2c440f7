/* Folded boxes (sphinx-togglebutton: solutions, dropdowns) open and close from anywhere in
 * their title. The toggle's own click handler only knows the title, the button and its icon:
 * a click on anything else in the title (sphinx-exercise writes the "Solution to Exercise 3"
 * title as a link to the exercise) followed the link and threw "button is not defined".
 * Such clicks, by mouse or keyboard, are turned into a click on the title itself. */
document.addEventListener("click", function (event) {
  var target = event.target;
  if (!(target instanceof Element)) return;
  var title = target.closest(".toggle > .admonition-title");
  if (!title || target === title || target.closest(".toggle-button")) return;
  event.preventDefault();
  event.stopPropagation();
  title.click();
}, true);

/* plotly.js (1.7 MB) is fetched only when an interactive view comes near the screen, not
 * with the page. The loader that ddg.plotting writes beside each view draws it through
 * window.__ddgPlotly.then(draw) and creates that promise itself only if it does not exist;
 * here it is a thenable that collects the views' draw functions and fetches the bundle
 * (the one ddg.plotting.PLOTLY_BUNDLE names, below the site root) when the first view is
 * within a screen's height of the viewport. Without IntersectionObserver it loads at once. */
(function () {
  var pending = [], state = "idle";  // idle -> loading -> ready | failed
  function load() {
    if (state !== "idle") return;
    state = "loading";
    var root = document.documentElement.getAttribute("data-content_root") || "";
    var s = document.createElement("script");
    s.src = root + "_vendor/plotly/plotly-gl3d.min.js";
    s.onload = function () {
      state = "ready";
      pending.splice(0).forEach(function (draw) { draw(); });
    };
    s.onerror = function () {
      state = "failed";
      console.error("could not load " + s.src);
    };
    document.head.appendChild(s);
  }
  function watch() {
    var views = document.querySelectorAll("div.ddg-interactive");
    if (!views.length) return;
    if (!("IntersectionObserver" in window)) { load(); return; }
    var seen = new IntersectionObserver(function (entries) {
      if (entries.some(function (e) { return e.isIntersecting; })) {
        seen.disconnect();
        load();
      }
    }, {rootMargin: "100% 0px"});
    views.forEach(function (v) { seen.observe(v); });
  }
  if (!window.__ddgPlotly && !window.Plotly) {
    window.__ddgPlotly = {
      then: function (draw) {
        if (state === "ready") draw(); else pending.push(draw);
        return this;
      }
    };
    if (document.readyState === "loading") {
      document.addEventListener("DOMContentLoaded", watch);
    } else {
      watch();
    }
  }
})();

/* Display formulas wider than their column scroll sideways; those (and only those) get the
 * class "ddg-scrolls", which draws the scroll cue of ddg.css. Checked when MathJax has
 * typeset the page and again whenever a formula's box changes size (a window resized, a
 * folded box opened). */
(function () {
  function mark(el) {
    el.classList.toggle("ddg-scrolls", el.scrollWidth > el.clientWidth + 1);
  }
  function start() {
    var formulas = document.querySelectorAll('div.math mjx-container[display="true"]');
    formulas.forEach(mark);
    if ("ResizeObserver" in window) {
      var watcher = new ResizeObserver(function (entries) {
        entries.forEach(function (e) { mark(e.target); });
      });
      formulas.forEach(function (el) { watcher.observe(el); });
    }
  }
  window.addEventListener("load", function () {
    var mj = window.MathJax, ready = mj && mj.startup && mj.startup.promise;
    if (ready) ready.then(start); else start();
  });
})();
