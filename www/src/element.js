// The element module, built as a2c-playground.js next to index.html: a page
// that loads it has <a2c-playground> and, through it, <a2c-run> and
// <a2c-figure> (elements/).

import './elements/playground-element.js';
