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
