// Progressive enhancement of the forms; every page works without it.
// On every page with the Device worn section (the calculator, the population), it shows only
// the chosen kind's inputs (none, an exoskeleton's legs, a prosthesis' leg, what it replaces
// and the residual limb), and its part masses' unit. On the calculator, a device's fit page
// and a sizing page that asks for the patient (the same patient fields):
// - a unit switch never changes what was typed: beside the field, the typed value is shown
//   in the other unit as you type (1 lb = 0.45359237 kg, 1 in = 2.54 cm), as the server
//   writes it on a result page (app/web/units.py, conversions);
// - only the height inputs of the chosen unit are shown (on the population's form too);
// - the explicit phase durations are shown only for "Explicit phase durations";
// - after Calculate the answer (results or the values to check) takes the focus.
// Wherever there is one (the calculator's results, a fit's settings sheet), a Print button
// appears. On a device profile's form, a joint's motor fields show only while the joint is
// ticked powered.
(function () {
  "use strict";
  var KG_PER_LB = 0.45359237;
  var M_PER_IN = 0.0254;
  // A sizing page opened directly asks for the patient with the calculator's fields.
  var units = document.querySelector("form .patient-units");
  // The population's ranges take the same units: only its heights' inputs are switched.
  var form = document.getElementById("calculator") || document.getElementById("fit") ||
    (units && units.closest("form")) || document.getElementById("population");
  if (!form) { return; }

  // The field's text with a decimal comma read as a point, and its number; null if none.
  function typed(id) {
    var el = document.getElementById(id);
    var text = el ? String(el.value).trim().replace(",", ".") : "";
    var value = text === "" ? NaN : Number(text);
    return isFinite(value) ? { text: text, value: value } : null;
  }
  function checked(name) {
    var el = form.querySelector('input[name="' + name + '"]:checked');
    return el ? el.value : "";
  }
  function feetInches(metres) {
    var tenths = Math.round(metres / M_PER_IN * 10);
    var feet = Math.floor(tenths / 120);
    return feet + " ft " + ((tenths - 120 * feet) / 10).toFixed(1) + " in";
  }
  function show(name, pair) {
    var el = document.getElementById(name + "-conversion");
    if (el) { el.textContent = pair ? pair[0] + " = " + pair[1] : ""; }
  }

  function massPair() {
    var m = typed("mass");
    if (!m) { return null; }
    return checked("mass_unit") === "lb"
      ? [m.text + " lb", (m.value * KG_PER_LB).toFixed(1) + " kg"]
      : [m.text + " kg", (m.value / KG_PER_LB).toFixed(1) + " lb"];
  }
  function heightPair() {
    var unit = checked("height_unit");
    if (unit === "ftin") {
      var ft = typed("height_ft"), inch = typed("height_in");
      if (!ft && !inch) { return null; }
      var parts = [];
      if (ft) { parts.push(ft.text + " ft"); }
      if (inch) { parts.push(inch.text + " in"); }
      var inches = (ft ? ft.value : 0) * 12 + (inch ? inch.value : 0);
      return [parts.join(" "), (inches * M_PER_IN * 100).toFixed(1) + " cm"];
    }
    var h = typed("height");
    if (!h) { return null; }
    return [h.text + " " + unit, feetInches(unit === "cm" ? h.value / 100 : h.value)];
  }
  function seatPair() {
    var s = typed("seat");
    if (!s) { return null; }
    return checked("seat_unit") === "in"
      ? [s.text + " in", (s.value * M_PER_IN * 100).toFixed(1) + " cm"]
      : [s.text + " cm", (s.value / (M_PER_IN * 100)).toFixed(1) + " in"];
  }
  function showHeight() {
    var unit = checked("height_unit");
    form.querySelector(".height-metric").hidden = unit === "ftin";
    form.querySelector(".height-imperial").hidden = unit !== "ftin";
  }
  function update() {
    showHeight();
    show("mass", massPair());
    show("height", heightPair());
    show("seat", seatPair());
  }
  update();
  ["mass", "height", "height_ft", "height_in", "seat"].forEach(function (id) {
    var el = document.getElementById(id);
    if (el) { el.addEventListener("input", update); }
  });
  ["mass_unit", "height_unit", "seat_unit"].forEach(function (name) {
    form.querySelectorAll('input[name="' + name + '"]').forEach(function (el) {
      el.addEventListener("change", update);
    });
  });

  function showDurations() {
    var custom = checked("pace") === "custom";
    ["t1", "t2"].forEach(function (id) {
      var el = document.getElementById(id);
      if (el) { el.closest(".field").hidden = !custom; }
    });
  }
  showDurations();
  form.querySelectorAll('input[name="pace"]').forEach(function (el) {
    el.addEventListener("change", showDurations);
  });

  // The form's action ends in #answer: the browser scrolls there; the focus follows it.
  var answer = document.getElementById("answer");
  if (answer && window.location.hash === "#answer" && document.activeElement !== answer) {
    answer.focus();
  }
})();

// A report's reference fields, repeated at the foot of every printed page: the rule of the
// page's margin box (static/app.css, @page report) rewritten with what is typed.
(function () {
  "use strict";
  var inputs = document.querySelectorAll(".report-ids input");
  var sheet = Array.prototype.find.call(document.styleSheets, function (s) {
    return s.href && s.href.indexOf("app.css") !== -1;
  });
  if (!inputs.length || !sheet) { return; }
  var index = null;
  function quoted(text) { return '"' + text.replace(/[\\"]/g, "\\$&").replace(/\n/g, " ") + '"'; }
  function write() {
    var text = Array.prototype.map.call(inputs, function (el) {
      var label = document.querySelector('label[for="' + el.id + '"]');
      return (label ? label.textContent : "") + ": " + (el.value.trim() || "____________");
    }).join(" · ");
    if (index !== null) { sheet.deleteRule(index); }
    index = sheet.insertRule("@page report { @bottom-left { content: " + quoted(text) + "; } }", sheet.cssRules.length);
  }
  write();
  inputs.forEach(function (el) { el.addEventListener("input", write); });
})();

// Every printed page's number, in the page's own words ("Page {page} of {pages}", from the
// catalogue): the rule of the margin box (static/app.css, @page) rewritten with them.
(function () {
  "use strict";
  var words = document.querySelector('meta[name="page-numbers"]');
  var sheet = Array.prototype.find.call(document.styleSheets, function (s) {
    return s.href && s.href.indexOf("app.css") !== -1;
  });
  if (!words || !sheet) { return; }
  var content = words.content.split(/(\{pages?\})/).filter(Boolean).map(function (part) {
    if (part === "{page}") { return "counter(page)"; }
    if (part === "{pages}") { return "counter(pages)"; }
    return '"' + part.replace(/[\\"]/g, "\\$&") + '"';
  }).join(" ");
  sheet.insertRule("@page { @bottom-right { content: " + content + "; } }", sheet.cssRules.length);
})();

(function () {
  "use strict";
  var print = document.querySelector(".print-button");
  if (print) {
    print.hidden = false;
    print.addEventListener("click", function () { window.print(); });
  }
})();

(function () {
  "use strict";
  var section = document.getElementById("device-worn");
  if (!section) { return; }
  function checked(name) {
    var el = section.querySelector('input[name="' + name + '"]:checked');
    return el ? el.value : "";
  }

  function showDevice() {
    var kind = checked("device");
    var oneLeg = kind === "prosthesis" || (kind === "exoskeleton" && checked("device_legs") === "one");
    section.querySelector(".device-details").hidden = kind === "none";
    section.querySelector(".device-exoskeleton").hidden = kind !== "exoskeleton";
    section.querySelector(".device-prosthesis").hidden = kind !== "prosthesis";
    section.querySelector(".device-one-leg").hidden = !oneLeg;
    var unit = "[" + (checked("device_unit") || "kg") + "]";
    section.querySelectorAll('.device-parts label[for$="_mass"] .unit').forEach(function (el) {
      el.textContent = unit;
    });
  }
  showDevice();
  ["device", "device_legs", "device_unit"].forEach(function (name) {
    section.querySelectorAll('input[name="' + name + '"]').forEach(function (el) {
      el.addEventListener("change", showDevice);
    });
  });
})();

(function () {
  "use strict";
  document.querySelectorAll(".joint-actuator").forEach(function (joint) {
    var powered = joint.querySelector('input[type="checkbox"]');
    var fields = joint.querySelector(".motor-fields");
    if (!powered || !fields) { return; }
    function show() { fields.hidden = !powered.checked; }
    show();
    powered.addEventListener("change", show);
  });
})();
