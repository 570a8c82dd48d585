// The one stylesheet every element's shadow root adopts: built once per page.

import css from '../style.css?inline';
import uplotCss from 'uplot/dist/uPlot.min.css?inline';

let sheet = null;
export function styleSheet() {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(uplotCss + css);
  }
  return sheet;
}
