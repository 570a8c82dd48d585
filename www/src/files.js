// Saving text as a file and reading a chosen file back, for the element's
// export and import buttons.

// Files larger than this are refused before they are read: no weights or run
// of this playground comes near it, and a huge file would stall the tab.
export const MAX_FILE_BYTES = 64 * 1024 * 1024;

export function download(text, filename, type) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = filename;
  a.click();
  // The click has started the download by the next task.
  setTimeout(() => URL.revokeObjectURL(url), 0);
}

// The text of the file chosen in `input`, or an Error saying why not.
export async function chosenText(input) {
  const file = input.files[0];
  input.value = '';
  if (!file) throw new Error('no file was chosen');
  if (file.size > MAX_FILE_BYTES) throw new Error(`${file.name} is ${(file.size / 1e6).toFixed(0)} MB, larger than any file this playground saves`);
  return { name: file.name, text: await file.text() };
}
