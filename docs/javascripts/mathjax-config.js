// MathJax 2.7, served from the site's own mathjax/ folder (scripts/docs.sh copies it there):
// typeset only what pymdownx.arithmatex marked, \( \) inline and \[ \] as display.
window.MathJax = {
  tex2jax: {
    inlineMath: [["\\(", "\\)"]],
    displayMath: [["\\[", "\\]"]],
    processEscapes: true,
    processEnvironments: true,
    ignoreClass: ".*|",
    processClass: "arithmatex",
  },
  "HTML-CSS": {availableFonts: ["TeX"], imageFont: null},
  CommonHTML: {webFont: "TeX"},
  menuSettings: {zoom: "None"},
  showMathMenu: false,
};
