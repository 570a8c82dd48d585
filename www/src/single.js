// The single-file page (a2c-playground.html): embed.html's figure, with its
// page's styles, built into one file (vite.config.js, mode "single").

import './page.css';
import './embed.js';
